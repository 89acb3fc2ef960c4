// My tasks (and, for administrators, everyone's with filters): live status, robot, planned
// start and end, what the robot does for the task right now; cancel.
import { api, el, requireSignIn, live, hhmm, taskWhere } from '/common.js';

const me = await requireSignIn();
const filters = document.getElementById('filters');
const message = document.getElementById('tasks-message');
const body = document.querySelector('#tasks tbody');
const statuses = new Map();
let tasks = [];

if (me.administrator) {
  filters.hidden = false;
  const scope = new URLSearchParams(location.search).get('scope');
  if (scope === 'all') filters.scope.value = 'all';
}
filters.addEventListener('change', load);
filters.addEventListener('input', render);
filters.addEventListener('submit', ev => ev.preventDefault());

async function load() {
  const q = new URLSearchParams({ scope: filters.scope.value });
  if (filters.robot.value) q.set('robot', filters.robot.value);
  if (filters.status.value) q.set('status', filters.status.value);
  document.getElementById('title').textContent = filters.scope.value === 'all' ? 'All tasks' : 'My tasks';
  try {
    tasks = (await api('tasks?' + q)).tasks.reverse();
    render();
  } catch (e) {
    message.textContent = 'Cannot load the tasks: ' + e.message;
  }
}

function nowDoing(t) {
  const s = statuses.get(t.robot);
  if (!s || s.task !== t.id) return t.status === 'active' ? 'starting' : '';
  return [s.action, s.destination && `to ${s.destination}`].filter(Boolean).join(' ');
}

function render() {
  const owner = filters.owner.value.toLowerCase();
  const rows = tasks.filter(t => !owner || t.owner.toLowerCase().includes(owner)).map(t => {
    const open = !['completed', 'cancelled', 'failed'].includes(t.status);
    const cancel = open ? el('button', { type: 'button', class: 'danger', 'data-cancel': t.id,
                                         'aria-label': `cancel task ${t.id}`, onclick: () => cancelTask(t) }, 'Cancel') : '';
    const what = [el('strong', {}, t.type), ' ', taskWhere(t)];
    if (t.message) what.push(el('div', { class: 'muted task-message' }, '“', t.message, '”'));
    return el('tr', { 'data-task': t.id },
      el('td', {}, t.id), el('td', {}, what), el('td', {}, t.owner),
      el('td', { class: 'status-' + t.status }, t.status), el('td', {}, t.robot || '-'),
      el('td', {}, `${hhmm(t.planned_start)}–${hhmm(t.planned_end)}`, el('div', { class: 'muted' },
        `window ${hhmm(t.window_start)}–${hhmm(t.window_end)}`)),
      el('td', { class: 'doing' }, nowDoing(t)), el('td', {}, cancel));
  });
  body.replaceChildren(...rows);
  if (!rows.length) body.append(el('tr', {}, el('td', { colspan: 8, class: 'muted' }, 'No tasks.')));
}

async function cancelTask(t) {
  message.textContent = '';
  try {
    await api(`tasks/${t.id}`, { method: 'DELETE' });
    message.textContent = `Task ${t.id} cancelled.`;
    message.className = 'ok';
  } catch (e) {
    message.textContent = `Task ${t.id} not cancelled: ${e.message}`;
    message.className = 'error';
  }
  load();
}

let reload;
const soon = () => { clearTimeout(reload); reload = setTimeout(load, 300); };
live({
  snapshot: d => {
    for (const s of d.robots) statuses.set(s.robot, s);
    const select = filters.robot;
    for (const id of d.fleet) if (![...select.options].some(o => o.value === id)) select.append(el('option', { value: id }, id));
    load();
  },
  poses: d => {
    let changed = false;
    for (const s of d.robots) {
      const old = statuses.get(s.robot);
      if (!old || old.task !== s.task || old.action !== s.action) changed = true;
      statuses.set(s.robot, s);
    }
    if (changed) soon();
  },
  schedule: soon,
  task: soon,
});
