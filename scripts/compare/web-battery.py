"""The web half of scripts/compare-outputs: sends a fixed set of requests to one running
`hydrostage serve` and saves every answer (status line, content type and body, byte for
byte) to OUT_DIR/NN-name.txt, for comparison with another revision's server.

    python3 web-battery.py http://127.0.0.1:PORT EXAMPLES_DIR OUT_DIR

Every route of the API is asked (GET /api/presets; POST /api/simulate, /api/check,
/api/compare, /api/sweep, /api/optimize), plus the page and its assets and a few errors
(a bad value, a bad body, a wrong method, an unknown route). Request bodies are made only
from the example files (and from the presets the server answers, which are themselves
compared), so both servers get the same bytes. Python 3.11+ (tomllib), standard library
only; every address is the loopback one given.
"""

import json
import os
import sys
import tomllib
import urllib.error
import urllib.request

BASE, EXAMPLES, OUT = sys.argv[1].rstrip("/"), sys.argv[2], sys.argv[3]
os.makedirs(OUT, exist_ok=True)
count = 0


def ask(name, method, path, body=None):
    """One request; writes what came back; returns the body."""
    global count
    count += 1
    data = None
    if body is not None:
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(BASE + path, data=data, method=method)
    req.add_header("Content-Type", "application/json")
    try:
        with urllib.request.urlopen(req, timeout=300) as r:
            status, ctype, answer = r.status, r.headers.get("Content-Type"), r.read()
    except urllib.error.HTTPError as e:
        status, ctype, answer = e.code, e.headers.get("Content-Type"), e.read()
    with open(os.path.join(OUT, f"{count:02d}-{name}.txt"), "wb") as f:
        f.write(f"{method} {path}\nstatus {status}\ncontent-type {ctype}\n\n".encode())
        f.write(answer)
    return answer


def example(name):
    """An example rocket file as the JSON the page sends (the TOML's tables as objects)."""
    with open(os.path.join(EXAMPLES, name), "rb") as f:
        return tomllib.load(f)


examples = sorted(n for n in os.listdir(EXAMPLES) if n.endswith(".toml"))
table1 = example("chang-weng-table1.toml")

# The presets, then every preset's rocket flown (10 points a branch).
presets = json.loads(ask("presets", "GET", "/api/presets"))["presets"]
for p in presets:
    ask(f"simulate-preset-{p['id']}", "POST", "/api/simulate?points=10", p["rocket"])

# Every example: simulate (default points), check and compare.
for name in examples:
    stem = name[:-5]
    rocket = example(name)
    ask(f"simulate-{stem}", "POST", "/api/simulate", rocket)
    ask(f"check-{stem}", "POST", "/api/check", rocket)
    ask(f"compare-{stem}", "POST", "/api/compare", rocket)

# Table 1 with every sample, with few, under both models and integrators.
ask("simulate-table1-all", "POST", "/api/simulate?points=all", table1)
ask("simulate-table1-50", "POST", "/api/simulate?points=50", table1)
for model in ("chang-weng", "refined"):
    for integrator in ("euler", "dopri5"):
        r = json.loads(json.dumps(table1))
        r["simulation"]["model"], r["simulation"]["integrator"] = model, integrator
        ask(f"simulate-table1-{model}-{integrator}", "POST", "/api/simulate?points=all", r)

# Sweeps: a range, a list with a point that cannot fly, another figure minimised.
ask("sweep-range", "POST", "/api/sweep",
    {"rocket": table1, "path": "stage.1.water_volume", "from": 0.0004, "to": "1 L", "points": 7})
ask("sweep-values", "POST", "/api/sweep",
    {"rocket": table1, "path": "stage.1.water_volume", "values": ["1 L", "3 L"]})
ask("sweep-minimize", "POST", "/api/sweep",
    {"rocket": table1, "path": "check_valve.pressure_difference", "from": "0 atm", "to": "6 atm",
     "points": 5, "figure": "flight_time_s", "goal": "minimize"})

# Optimize: one variable (Brent), two (Nelder-Mead).
ask("optimize-1", "POST", "/api/optimize",
    {"rocket": table1, "variables": [{"path": "stage.1.water_volume", "lower": 0.0003, "upper": 0.0015}]})
ask("optimize-2", "POST", "/api/optimize",
    {"rocket": table1, "max_iterations": 20, "variables": [
        {"path": "stage.1.water_volume", "lower": "300 mL", "upper": "1.5 L"},
        {"path": "check_valve.pressure_difference", "lower": "1 atm", "upper": "5 atm"}]})

# Errors.
bad = json.loads(json.dumps(table1))
bad["stage"][0]["dry_mass"] = "3 L"
for route in ("simulate", "check", "compare"):
    ask(f"error-bad-value-{route}", "POST", f"/api/{route}", bad)
ask("error-bad-points", "POST", "/api/simulate?points=1", table1)
ask("error-not-json", "POST", "/api/simulate", b"{not json")
ask("error-array", "POST", "/api/simulate", [1, 2])
ask("error-sweep-missing", "POST", "/api/sweep", {"rocket": table1})
ask("error-get-simulate", "GET", "/api/simulate")
ask("error-no-route", "GET", "/api/nothing")

# The page and its assets.
for path in ("/", "/index.html", "/app.js", "/style.css", "/vendor/uPlot.iife.min.js",
             "/vendor/uPlot.min.css"):
    ask("page" + path.replace("/", "_"), "GET", path)

print(f"web battery: {count} requests")
