// The header's "token" control, for servers run with --token-file: a button that opens a small
// form to type the access token (kept by token.js, sent by api.js) or clear it. It says when the
// server refused a request with 401, and pages show unauthorizedNotice() where the refusal
// happened, whose button opens this control; nothing the user typed on the page is touched.
// The form never navigates, so the token never reaches the URL.
import { h, replaceChildren } from './dom.js';
import { hasToken, onUnauthorized, setToken } from './api.js';
import { loadToken, saveToken, tokenStorageKey } from './token.js';

const changeListeners = new Set();
let control = null; // the mounted control's {open()}

// listener(token) after the token was saved or cleared (here or in another tab).
export function onTokenChange(listener) {
  changeListeners.add(listener);
  return () => changeListeners.delete(listener);
}

export const openTokenControl = () => control?.open();

// host: the header's element. Reads the stored token into api.js first, so the page's first
// requests already carry it.
export function mountTokenControl(host) {
  setToken(loadToken());
  let refused = false; // a 401 since the token last changed
  const input = h('input', {
    type: 'password', name: 'token', autocomplete: 'off', spellcheck: false, size: 28,
    placeholder: 'access token', 'aria-label': 'access token',
  });
  const button = h('button', { type: 'button', class: 'token-button', 'data-testid': 'token-button', 'aria-expanded': 'false', onclick: () => (form.hidden ? open() : close()) });
  const note = h('p', { class: 'hint', 'data-testid': 'token-note' });
  const form = h('form', { class: 'token-form', 'data-testid': 'token-form', hidden: true, onsubmit: (ev) => { ev.preventDefault(); apply(input.value); } },
    h('label', {}, 'token ', input),
    h('button', { type: 'submit', class: 'primary', 'data-action': 'save-token' }, 'Save'),
    h('button', { type: 'button', 'data-action': 'clear-token', onclick: () => apply('') }, 'Clear'),
    note);

  function render() {
    const set = hasToken();
    const state = refused ? (set ? 'refused' : 'needed') : (set ? 'set' : 'none');
    host.dataset.state = state;
    button.classList.toggle('needed', refused);
    button.textContent = { none: 'token', set: 'token ✓', needed: 'token needed', refused: 'token refused' }[state];
    button.title = {
      none: 'no access token set (only servers run with --token-file need one)',
      set: 'an access token is set for this server',
      needed: 'the server needs an access token: click to set one',
      refused: 'the server refused the access token: click to change it',
    }[state];
    note.textContent = `${set ? 'A token is set. ' : ''}Kept in this browser for this server (localStorage), sent as Authorization: Bearer; never put in links.`;
  }
  function open() {
    form.hidden = false;
    button.setAttribute('aria-expanded', 'true');
    input.focus();
  }
  function close() {
    form.hidden = true;
    button.setAttribute('aria-expanded', 'false');
  }
  function changed(token) {
    refused = false;
    render();
    for (const listener of changeListeners) listener(token);
  }
  function apply(value) {
    const token = saveToken(value);
    setToken(token);
    input.value = '';
    close();
    changed(token);
  }

  onUnauthorized(() => {
    refused = true;
    render();
  });
  // Another tab saved or cleared the token of this server.
  window.addEventListener('storage', (ev) => {
    if (ev.key !== tokenStorageKey) return;
    const token = loadToken();
    setToken(token);
    changed(token);
  });

  replaceChildren(host, button, form);
  render();
  control = { open };
}

// Where a request was refused with 401: says a token is needed (or that the one set was
// refused), the server's message, and a button that opens the control. then: what to do once
// it is set ("submit again", "the page reloads").
export function unauthorizedNotice(err, { then = 'try again', testid = 'token-needed' } = {}) {
  const lead = hasToken()
    ? 'The server refused the access token set in this browser'
    : 'This server needs an access token';
  return h('p', { class: 'server-error token-needed', 'data-testid': testid, role: 'alert' },
    `${lead} (${err.code ?? 'unauthorized'}: ${err.message}). `,
    h('button', { type: 'button', class: 'link', 'data-action': 'open-token', onclick: openTokenControl },
      hasToken() ? 'Change the token' : 'Set a token'),
    `, then ${then}.`);
}
