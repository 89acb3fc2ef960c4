// The live map: the floor as map_svg draws it (/api/v1/map.svg), every robot at its pose from
// the live stream with its heading, the way to its destination and its mode; the people of a
// simulated fleet; a robot's status and schedule when chosen.
import { api, el, svg, requireSignIn, live, hhmm, taskWhere } from '/common.js';

const MODE_COLOUR = { executing: '#1f77b4', 'in-dialog': '#9467bd', blocked: '#ff7f0e', lost: '#d62728',
                      fault: '#8c1c13', idle: '#7f7f7f' };
const MODE_TEXT = { executing: 'working', 'in-dialog': 'in dialog', blocked: 'stopped for a person', lost: 'lost',
                    fault: 'fault', idle: 'idle' };

await requireSignIn();
const map = await api('map');
const f = map.frame;
const places = new Map(map.places.map(p => [p.id, p]));
const floor = document.getElementById('floor');
floor.setAttribute('viewBox', `0 0 ${f.width} ${f.height}`);
const image = document.getElementById('floor-image');
image.setAttribute('width', f.width);
image.setAttribute('height', f.height);
const px = x => (x - f.origin_x) * f.scale;
const py = y => (f.top - y) * f.scale;

const robotsLayer = document.getElementById('robots');
const pathsLayer = document.getElementById('paths');
const peopleLayer = document.getElementById('people');
const list = document.getElementById('robot-list');
const robots = new Map();     // id -> {g, body, heading, label, path, button, status}
const schedules = new Map();  // id -> schedule
let selected = null;
let updates = 0;
let since = performance.now();

function robotNode(id) {
  let r = robots.get(id);
  if (r) return r;
  const g = svg('g', { class: 'robot', tabindex: '0', role: 'button', 'aria-label': `robot ${id}`, 'data-robot': id });
  const body = svg('circle', { class: 'body', r: 9, fill: '#7f7f7f', stroke: '#fff', 'stroke-width': 2 });
  const heading = svg('line', { x1: 0, y1: 0, x2: 14, y2: 0, stroke: '#000', 'stroke-width': 3 });
  const label = svg('text', { x: 12, y: -10 }, id);
  g.append(body, heading, label);
  g.addEventListener('click', () => choose(id));
  g.addEventListener('keydown', ev => { if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); choose(id); } });
  robotsLayer.append(g);
  const path = svg('line', { stroke: '#1f77b4', 'stroke-width': 2, 'stroke-dasharray': '6 4', opacity: 0.7 });
  pathsLayer.append(path);
  const button = el('button', { type: 'button', 'data-robot': id, onclick: () => choose(id) }, id);
  list.append(el('li', {}, button));
  r = { g, body, heading, label, path, button, status: null };
  robots.set(id, r);
  return r;
}

function draw(status) {
  const r = robotNode(status.robot);
  r.status = status;
  window.__firstDraw ??= performance.now();  // measured by the browser test
  const x = px(status.x), y = py(status.y);
  r.g.setAttribute('transform', `translate(${x.toFixed(1)} ${y.toFixed(1)})`);
  r.g.dataset.x = x.toFixed(1);
  r.g.dataset.y = y.toFixed(1);
  r.heading.setAttribute('x2', (14 * Math.cos(status.theta)).toFixed(1));
  r.heading.setAttribute('y2', (-14 * Math.sin(status.theta)).toFixed(1));
  const silent = status.reporting === false;
  const colour = silent ? '#d62728' : MODE_COLOUR[status.mode] || '#7f7f7f';
  r.body.setAttribute('fill', colour);
  const dest = places.get(status.destination);
  if (dest && status.task) {
    r.path.setAttribute('x1', x); r.path.setAttribute('y1', y);
    r.path.setAttribute('x2', px(dest.x)); r.path.setAttribute('y2', py(dest.y));
    r.path.setAttribute('stroke', colour);
    r.path.style.display = '';
  } else {
    r.path.style.display = 'none';
  }
  const mode = silent ? 'not reporting' : MODE_TEXT[status.mode] || status.mode;
  r.g.setAttribute('aria-label', `robot ${status.robot}, ${mode}` + (status.task ? `, task ${status.task}` : ''));
  r.button.replaceChildren(el('span', { class: `dot mode-${silent ? 'lost' : status.mode}` }),
                           `${status.robot}: ${mode}` + (status.task ? ` · task ${status.task}` : ''));
  if (selected === status.robot) showDetails();
}

function drawPeople(people) {
  peopleLayer.replaceChildren(...people.map(p => {
    const g = svg('g', { class: 'person', transform: `translate(${px(p.x).toFixed(1)} ${py(p.y).toFixed(1)})` });
    g.append(svg('circle', { r: 6 }), svg('title', {}, `person ${p.id}: ${p.activity}`));
    return g;
  }));
}

function choose(id) {
  selected = id;
  for (const [rid, r] of robots) r.g.classList.toggle('selected', rid === id);
  showDetails();
}

function showDetails() {
  const r = robots.get(selected);
  if (!r) return;
  const s = r.status;
  document.getElementById('details-title').textContent = `Robot ${selected}`;
  const facts = el('dl', { class: 'facts' });
  const add = (k, v) => facts.append(el('dt', {}, k), el('dd', {}, v ?? '-'));
  if (s) {
    add('Mode', s.reporting === false ? `not reporting (last: ${MODE_TEXT[s.mode] || s.mode})` : MODE_TEXT[s.mode] || s.mode);
    add('Task', s.task ? `${s.task} (${s.task_type})` : 'none');
    add('Doing', s.action || '-');
    add('Destination', s.destination || '-');
    add('ETA', hhmm(s.eta));
    add('Carrying', s.carrying.length ? s.carrying.join(', ') : 'nothing');
    add('Pose', `${s.x.toFixed(2)}, ${s.y.toFixed(2)} m, ${(s.theta * 180 / Math.PI).toFixed(0)}°`);
    add('Localization', `${Math.round(s.confidence * 100)} %`);
  }
  const sched = schedules.get(selected);
  const tasks = el('ol', { id: 'details-schedule' });
  for (const t of sched?.tasks || [])
    tasks.append(el('li', {}, `task ${t.id} · ${t.type} · ${taskWhere(t)} · ${hhmm(t.planned_start)}–${hhmm(t.planned_end)} · ${t.status}`));
  document.getElementById('details-body').replaceChildren(facts, el('h3', {}, 'Schedule'),
    (sched?.tasks?.length ? tasks : el('p', { class: 'muted' }, 'No tasks planned.')));
}

function onPoses(data) {
  for (const s of data.robots) draw(s);
  drawPeople(data.people);
  updates++;
  const now = performance.now();
  if (now - since > 2000) {
    document.getElementById('rate').textContent = `${(updates * 1000 / (now - since)).toFixed(1)} updates/s`;
    updates = 0; since = now;
  }
}

live({
  snapshot: data => {
    for (const s of data.schedules) schedules.set(s.robot, s);
    for (const id of data.fleet) robotNode(id);
    onPoses(data);
  },
  poses: onPoses,
  schedule: s => { schedules.set(s.robot, s); if (selected === s.robot) showDetails(); },
  server: data => { for (const id of data.robots) robotNode(id); },
});
