// What every page of the website shares: calls to the JSON API (with the session's CSRF token
// on every change), the navigation bar, the live stream (Server-Sent Events) with a banner
// when the website or the fleet's server is lost, and building DOM from data as text only.
// Data from the server is never parsed as HTML: el() sets textContent.

export const SVG_NS = 'http://www.w3.org/2000/svg';

// el('td', {class: 'x'}, 'text', child, ...): strings become text nodes.
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on')) node.addEventListener(k.slice(2), v);
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children.flat()) {
    if (c === undefined || c === null) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return node;
}

export function svg(tag, attrs = {}, text) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (text !== undefined) node.textContent = String(text);
  return node;
}

let csrf = '';
export let me = null;

export class ApiError extends Error {
  constructor(status, error) {
    super(error?.reason || `HTTP ${status}`);
    this.http = status;
    this.error = error || {};
  }
}

export async function api(path, { method = 'GET', body } = {}) {
  const headers = {};
  if (method !== 'GET') headers['X-CSRF-Token'] = csrf;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let res;
  try {
    res = await fetch('/api/v1/' + path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body),
                                           credentials: 'same-origin' });
  } catch (e) {
    showBanner('The website does not answer. Check that cobot-web runs; this page reconnects by itself.');
    throw new ApiError(0, { status: 'offline', reason: 'the website does not answer' });
  }
  let data = null;
  try { data = await res.json(); } catch { data = null; }
  if (!res.ok) throw new ApiError(res.status, data?.error);
  return data;
}

// UTC, as the fleet's times are: "14:05" or "2026-01-05 14:05".
export function hhmm(ms) {
  if (!ms) return '-';
  return new Date(ms).toISOString().slice(11, 16);
}
export function dateTime(ms) {
  if (!ms) return '-';
  return new Date(ms).toISOString().slice(0, 16).replace('T', ' ');
}

export function taskWhere(t) {
  if (t.type === 'DeliverObject') return `${t.object} from ${t.from} to ${t.to}`;
  if (t.type === 'MultiObjectDeliver') return t.stops.map(s => `${s.action} ${s.object} @ ${s.place}`).join(', ');
  if (t.type === 'DeliverMessage') return `message to ${t.to}`;
  return t.to;
}

let banner;
export function showBanner(text) {
  banner ??= document.getElementById('banner');
  if (!banner) return;
  banner.textContent = text;
  banner.hidden = false;
}
export function hideBanner() {
  banner ??= document.getElementById('banner');
  if (banner) banner.hidden = true;
}

// Signs the page in: who is signed in (or off to the sign-in page), and the navigation bar.
export async function requireSignIn() {
  try {
    me = await api('me');
  } catch (e) {
    if (e.http === 401) {
      location.href = '/index.html?next=' + encodeURIComponent(location.pathname);
      return new Promise(() => {});
    }
    throw e;
  }
  csrf = me.csrf;
  renderNav();
  return me;
}

export function setCsrf(token) { csrf = token; }

function renderNav() {
  const nav = document.getElementById('nav');
  if (!nav) return;
  const here = location.pathname;
  const links = [['map.html', 'Live map'], ['book.html', 'Book a task'], ['tasks.html', 'My tasks'],
                 ['schedule.html', 'Schedule']];
  if (me.administrator) links.push(['admin.html', 'Administration']);
  const list = el('ul', {});
  for (const [href, label] of links)
    list.append(el('li', {}, el('a', { href: '/' + href, 'aria-current': here.endsWith(href) ? 'page' : null }, label)));
  const out = el('button', { type: 'button', id: 'signout', onclick: async () => {
    try { await api('logout', { method: 'POST', body: {} }); } finally { location.href = '/index.html'; }
  } }, 'Sign out');
  nav.replaceChildren(el('span', { class: 'brand' }, 'CoBot fleet'), list,
                      el('span', { class: 'who', id: 'who' }, me.user + (me.administrator ? ' (administrator)' : '')), out);
}

// The live stream: calls handlers[event](data) for each event. EventSource reconnects by
// itself; the banner says when the website or the fleet's server is lost.
export function live(handlers) {
  let source;
  let serverUp = true;
  const connect = () => {
    source = new EventSource('/api/v1/events');
    for (const name of ['snapshot', 'poses', 'schedule', 'task', 'server', 'tick']) {
      source.addEventListener(name, ev => {
        const data = JSON.parse(ev.data);
        if (name === 'snapshot' || name === 'tick') serverUp = data.server !== false;
        if (name === 'server') serverUp = data.up;
        if (serverUp) hideBanner();
        else showBanner('The fleet\u2019s server does not answer on the bus. Reconnecting by itself; nothing you typed is lost.');
        handlers[name]?.(data);
      });
    }
    source.onerror = () => {
      showBanner('Lost the connection to the website. Reconnecting by itself; nothing you typed is lost.');
      if (source.readyState === EventSource.CLOSED) {
        // Closed for good (e.g. the session ended while the website restarted): check, then retry.
        setTimeout(async () => {
          try { await api('me'); } catch (e) { if (e.http === 401) { location.href = '/index.html'; return; } }
          connect();
        }, 2000);
      }
    };
  };
  connect();
}

// Keeps what was typed into a form across reloads and lost connections (sessionStorage).
export function keepDraft(form, key) {
  const saved = sessionStorage.getItem(key);
  if (saved) {
    try {
      for (const [name, value] of Object.entries(JSON.parse(saved))) {
        const field = form.elements.namedItem(name);
        if (field && field.type !== 'radio' && field.type !== 'checkbox' && 'value' in field) field.value = value;
      }
    } catch { /* a broken draft is dropped */ }
  }
  form.addEventListener('input', () => {
    const values = {};
    for (const f of form.elements) if (f.name && f.type !== 'radio' && f.type !== 'checkbox' && f.type !== 'password') values[f.name] = f.value;
    sessionStorage.setItem(key, JSON.stringify(values));
  });
  return () => sessionStorage.removeItem(key);
}
