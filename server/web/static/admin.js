// Administration: users and roles (add, make user or administrator, remove) and the audit log.
// The server decides every change; its refusal is shown as it gave it.
import { api, el, requireSignIn, dateTime } from '/common.js';

const me = await requireSignIn();
const message = document.getElementById('users-message');
if (!me.administrator) {
  document.querySelector('main').replaceChildren(el('h1', {}, 'Administration'), el('p', { class: 'error' }, 'Administrators only.'));
  throw new Error('not an administrator');
}

function say(text, ok) { message.textContent = text; message.className = ok ? 'ok' : 'error'; }

async function change(promise, done) {
  try { await promise; say(done, true); } catch (e) { say(e.message + (e.error?.field ? ` (${e.error.field})` : ''), false); }
  loadUsers();
}

async function loadUsers() {
  const { users } = await api('users');
  document.querySelector('#users tbody').replaceChildren(...users.map(u => {
    const name = encodeURIComponent(u.name);
    const role = u.administrator ? 'user' : 'administrator';
    return el('tr', {}, el('td', {}, u.name), el('td', {}, u.email), el('td', {}, u.administrator ? 'administrator' : 'user'),
      el('td', {},
        el('button', { type: 'button', class: 'danger', onclick: () => change(api(`users/${name}/role`, { method: 'POST', body: { role } }),
                                                                                `${u.name} is now ${role === 'user' ? 'a user' : 'an administrator'}.`) },
           `Make ${role}`), ' ',
        u.name === me.user ? '' : el('button', { type: 'button', class: 'danger', onclick: () => {
          if (confirm(`Remove ${u.name}?`)) change(api(`users/${name}`, { method: 'DELETE' }), `${u.name} removed.`);
        } }, 'Remove')));
  }));
}

async function loadAudit() {
  const { entries, more } = await api('audit');
  const rows = entries.slice().reverse().map(e => el('tr', {}, el('td', {}, dateTime(e.time)), el('td', {}, e.kind),
    el('td', {}, e.who), el('td', {}, e.identity), el('td', {}, e.robot || '-'), el('td', {}, e.detail)));
  document.querySelector('#audit tbody').replaceChildren(...rows);
  if (more) document.querySelector('#audit tbody').append(el('tr', {}, el('td', { colspan: 6, class: 'muted' }, 'More entries than one reply carries.')));
}

const form = document.getElementById('add-user');
form.addEventListener('submit', ev => {
  ev.preventDefault();
  change(api('users', { method: 'POST', body: { name: form.elements.namedItem('name').value, email: form.email.value, password: form.password.value,
                                                 administrator: form.administrator.checked } }),
         `${form.elements.namedItem('name').value} added.`).then(() => form.reset());
});

await Promise.all([loadUsers(), loadAudit()]);
setInterval(loadAudit, 10000);
