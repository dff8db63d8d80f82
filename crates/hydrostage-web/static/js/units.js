// Units and quantities: the units the form offers, conversions to and from SI, and the
// short number formats the page shows.

// Units the form offers per kind of value, and their factor to SI (temperature: offset too).
export const UNITS = {
  mass: { g: 1e-3, kg: 1 },
  volume: { mL: 1e-6, L: 1e-3, cm3: 1e-6, m3: 1 },
  pressure: { atm: 101325, bar: 1e5, psi: 6894.757293168, kPa: 1e3, Pa: 1 },
  area: { mm2: 1e-6, cm2: 1e-4, m2: 1 },
  length: { mm: 1e-3, cm: 1e-2, m: 1 },
  temperature: { C: 1, K: 1 },
  time: { ms: 1e-3, s: 1 },
  speed: { "m/s": 1, "km/h": 1 / 3.6, mph: 0.44704, kn: 1852 / 3600, "ft/s": 0.3048 },
  angle: { deg: 1 },
  density: { "kg/m3": 1, "g/cm3": 1000 },
  acceleration: { "m/s2": 1 },
  gas: { "J/(kg K)": 1 },
  number: { "": 1 },
};
// What a plain number means (SI), per kind.
export const SI = {
  mass: "kg", volume: "m3", pressure: "Pa", area: "m2", length: "m", temperature: "K",
  time: "s", speed: "m/s", density: "kg/m3", acceleration: "m/s2", gas: "J/(kg K)", number: "",
  // Angles are the exception: a bare number is degrees (the rocket file's own rule).
  angle: "deg",
};
// Units to show study values in, per SI unit of a parameter path.
export const DISPLAY = {
  "kg": ["g", 1e-3], "m³": ["mL", 1e-6], "Pa": ["atm", 101325], "m²": ["mm2", 1e-6],
  "m": ["mm", 1e-3], "s": ["s", 1], "K": ["K", 1], "kg/m³": ["kg/m3", 1],
  "m/s²": ["m/s2", 1], "m/s": ["m/s", 1], "J/(kg K)": ["J/(kg K)", 1], "": ["", 1],
  "rad": ["deg", Math.PI / 180],
};
// Paths whose values read better in another unit than their SI unit's usual one: a
// parachute's area in m² (a 45 cm canopy is 0.16 m², 160 000 mm²), its event height in m,
// the tube's length in cm.
export const PATH_DISPLAY = {
  "parachute.area": ["m2", 1], "parachute.height": ["m", 1], "launcher.tube_length": ["cm", 1e-2],
  "launcher.rail_length": ["m", 1], "launcher.pad_height": ["m", 1],
};

export function toSI(number, unit, kind) {
  if (kind === "temperature") return unit === "C" ? number + 273.15 : number;
  return number * (UNITS[kind][unit] ?? 1);
}
export function fromSI(si, unit, kind) {
  if (kind === "temperature") return unit === "C" ? si - 273.15 : si;
  return si / (UNITS[kind][unit] ?? 1);
}
// A short number for an input: up to 6 significant digits, no trailing zeros.
export function short(x) {
  if (!Number.isFinite(x)) return "";
  return String(Number(x.toPrecision(6)));
}
export function fmt(x, digits = 2) {
  return Number.isFinite(x) ? x.toFixed(digits) : "–";
}

// Splits a rocket-file value (a number in SI, or "600 mL") into [text, unit] for `kind`,
// adding the unit to the list when the form does not know it (nothing is lost).
export function splitValue(value, kind) {
  if (value === undefined || value === null) return ["", null];
  if (typeof value === "number") return [String(value), SI[kind]];
  const m = String(value).trim().match(/^([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*)$/);
  if (!m) return [String(value), null];
  const unit = m[2].replace(/\^/g, "").replace("³", "3").replace("²", "2").replace("°", "");
  if (unit === "") return [m[1], SI[kind]];
  const known = Object.keys(UNITS[kind]).find((u) => u.toLowerCase() === unit.toLowerCase());
  if (known) return [m[1], known];
  UNITS[kind][unit] = NaN; // unknown to the page, known to the server: offered as is
  return [m[1], unit];
}
