// The access token of a server run with --token-file (docs/server.md, "Security"), kept in this
// browser's localStorage under one key. localStorage is per origin, so each server keeps its
// own token; and the token is never part of a hash URL, so a shared #/ link cannot leak it.
// api.js sends it; token-control.js is the header's control. Pure apart from the storage, which
// the tests pass in.

export const tokenStorageKey = 'mpbench.token';

// localStorage can be missing (Node) or throw (storage disabled): then nothing is kept.
function defaultStorage() {
  try {
    return globalThis.localStorage ?? null;
  } catch {
    return null;
  }
}

// Tokens are single lines (the server reads one per line); spaces around a pasted one are noise.
export const normalizeToken = (value) => String(value ?? '').trim();

export function loadToken(storage = defaultStorage()) {
  try {
    return normalizeToken(storage?.getItem(tokenStorageKey));
  } catch {
    return '';
  }
}

// Saves the token (an empty one clears the key) and returns what was saved.
export function saveToken(value, storage = defaultStorage()) {
  const token = normalizeToken(value);
  try {
    if (token) storage?.setItem(tokenStorageKey, token);
    else storage?.removeItem(tokenStorageKey);
  } catch {
    // Storage refused (quota, disabled): the token still holds for this page's life.
  }
  return token;
}
