// Talking to the server: a GET (no body) or a JSON POST to the API. Every failure is thrown as
// `{ field, message }`: the API's error, or one made here when the server gave none.

export async function api(path, body) {
  const options = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  };
  let response;
  try {
    response = await fetch(path, options);
  } catch (e) {
    throw { field: null, message: `the server did not answer (${e.message})` };
  }
  const data = await response.json().catch(() => null);
  if (!response.ok) throw data?.error ?? { field: null, message: `${response.status} ${response.statusText}` };
  return data;
}
