// Booking: the five task types with places suggested from the map, a window from presets or
// given, or now / after the current task on a chosen robot. A refusal shows the server's reason
// at its field; an infeasible window offers the earliest time that fits as one click.
import { api, el, requireSignIn, hhmm, dateTime, keepDraft } from '/common.js';

const me = await requireSignIn();
const form = document.getElementById('book');
const result = document.getElementById('book-result');
const forgetDraft = keepDraft(form, 'book-draft');

const places = (await api('places')).places;
const datalist = document.getElementById('places');
for (const p of places) {
  datalist.append(el('option', { value: p.id }, p.name));
  for (const a of p.aliases) datalist.append(el('option', { value: a }, `${p.name} (${p.id})`));
}
if (me.administrator) document.getElementById('owner-field').hidden = false;

async function loadRobots() {
  try {
    const fleet = await api('fleet');
    const select = document.getElementById('robot');
    const chosen = select.value;
    select.replaceChildren(...fleet.robots.map(id => el('option', { value: id }, id)));
    if (chosen) select.value = chosen;
  } catch { /* the banner says it */ }
}
await loadRobots();

const TO_LABEL = { GoToLocation: 'Place', DeliverObject: 'Deliver to', DeliverMessage: 'Deliver the message to',
                   Telepresence: 'Place', MultiObjectDeliver: 'Place' };
function showType() {
  const type = form.type.value;
  document.querySelector('label[for="to"]').textContent = TO_LABEL[type];
  for (const part of form.querySelectorAll('[data-for]')) part.hidden = !part.dataset.for.split(' ').includes(type);
  if (type === 'MultiObjectDeliver' && !document.querySelector('#stops .stop-row')) { addStop('pickup'); addStop('dropoff'); }
}
function showWhen() {
  const when = form.querySelector('input[name="when"]:checked').value;
  document.getElementById('window-fields').hidden = when !== 'window';
  document.getElementById('robot-field').hidden = when !== 'now' && when !== 'after_current';
}
let stopCount = 0;
function addStop(action = 'pickup') {
  const n = ++stopCount;
  const row = el('div', { class: 'stop-row' },
    el('div', {}, el('label', { for: `stop-action-${n}` }, 'Action'),
       el('select', { id: `stop-action-${n}`, class: 'stop-action' },
          el('option', { value: 'pickup', selected: action === 'pickup' }, 'pick up'),
          el('option', { value: 'dropoff', selected: action === 'dropoff' }, 'drop off'))),
    el('div', {}, el('label', { for: `stop-place-${n}` }, 'Place'),
       el('input', { id: `stop-place-${n}`, class: 'stop-place', list: 'places', autocomplete: 'off' })),
    el('div', {}, el('label', { for: `stop-object-${n}` }, 'Object'), el('input', { id: `stop-object-${n}`, class: 'stop-object' })),
    el('button', { type: 'button', class: 'danger', 'aria-label': `remove stop ${n}`, onclick: () => row.remove() }, 'Remove'));
  document.getElementById('stops').append(row);
}
document.getElementById('add-stop').addEventListener('click', () => addStop());
form.type.addEventListener('change', showType);
for (const r of form.querySelectorAll('input[name="when"]')) r.addEventListener('change', showWhen);
showType();
showWhen();

const iso = ms => new Date(ms).toISOString().slice(0, 16);

// The window of a preset on the fleet's clock (UTC).
function presetWindow(when, now) {
  if (when === 'hour') return [now, now + 3600e3];
  const day = new Date(now);
  day.setUTCHours(0, 0, 0, 0);
  let start = day.getTime() + 13 * 3600e3, end = day.getTime() + 17 * 3600e3;
  if (now >= end) { start += 24 * 3600e3; end += 24 * 3600e3; }
  return [Math.max(now, start), end];
}

async function request(windowOverride) {
  const type = form.type.value;
  const when = form.querySelector('input[name="when"]:checked').value;
  const body = { type, email: form.email.value, priority: Number(form.priority.value || 1) };
  if (me.administrator && form.owner.value) body.owner = form.owner.value;
  if (type === 'DeliverObject') { body.from = form.from.value; body.object = form.object.value; }
  if (type === 'DeliverMessage') body.message = form.message.value;
  if (type === 'MultiObjectDeliver') {
    body.stops = [...document.querySelectorAll('#stops .stop-row')].map(row => ({
      action: row.querySelector('.stop-action').value, place: row.querySelector('.stop-place').value,
      object: row.querySelector('.stop-object').value }));
  } else {
    body.to = form.to.value;
  }
  if (windowOverride) {
    [body.start, body.end] = windowOverride;
  } else if (when === 'window') {
    body.start = form.start.value || undefined;
    body.end = form.end.value || undefined;
  } else if (when === 'now' || when === 'after_current') {
    body.mode = when;
    body.robot = form.robot.value;
  } else {
    const { now } = await api('fleet');
    [body.start, body.end] = presetWindow(when, now);
  }
  return body;
}

function fieldInput(field) {
  if (!field) return null;
  const stop = /^stops\[(\d+)\]\.(\w+)/.exec(field);
  if (stop) {
    const row = document.querySelectorAll('#stops .stop-row')[Number(stop[1])];
    return row?.querySelector(stop[2] === 'action' ? '.stop-action' : stop[2] === 'object' ? '.stop-object' : '.stop-place');
  }
  const name = field;
  return form.elements.namedItem(name);
}

async function submit(windowOverride) {
  for (const f of form.querySelectorAll('[aria-invalid]')) f.removeAttribute('aria-invalid');
  result.replaceChildren(el('p', {}, 'Booking…'));
  const button = document.getElementById('book-button');
  button.disabled = true;
  try {
    const body = await request(windowOverride);
    const r = await api('tasks', { method: 'POST', body });
    forgetDraft();
    result.replaceChildren(el('p', { class: 'ok', id: 'booked' },
      `Booked: task ${r.task_id} on ${r.robot}, planned ${hhmm(r.planned_start)}–${hhmm(r.planned_end)} (UTC). `,
      el('a', { href: '/tasks.html' }, 'My tasks')));
    result.dataset.taskId = r.task_id;
  } catch (e) {
    const err = e.error || {};
    const input = fieldInput(err.field);
    if (input) { input.setAttribute('aria-invalid', 'true'); input.focus(); }
    const parts = [el('p', { class: 'error', id: 'book-error' },
      (err.status === 'infeasible' ? 'It does not fit: ' : 'Refused: ') + (err.reason || e.message) +
      (err.field ? ` (${err.field})` : ''))];
    if (err.earliest_fit) {
      const body = await request();
      const toMs = v => (typeof v === 'number' ? v : Date.parse(v + 'Z'));
      const length = body.start && body.end ? toMs(body.end) - toMs(body.start) : 3600e3;
      const start = err.earliest_fit, end = start + (length > 0 ? length : 3600e3);
      parts.push(el('p', { class: 'offer' }, `The earliest start that fits is ${dateTime(start)} UTC. `,
        el('button', { type: 'button', id: 'book-offer', onclick: () => submit([iso(start), iso(end)]) },
           `Book from ${hhmm(start)} instead`)));
    } else if (err.no_fit_reason) {
      parts.push(el('p', { class: 'muted' }, 'No other time offered: ' + err.no_fit_reason));
    }
    result.replaceChildren(...parts);
  } finally {
    button.disabled = false;
  }
}

form.addEventListener('submit', ev => { ev.preventDefault(); submit(); });
