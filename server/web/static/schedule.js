// The schedule as a live Gantt chart: a row per robot, each task's window as a pale band and
// its planned interval as a bar coloured by type, a line at now; and the same as a table.
import { el, svg, requireSignIn, live, hhmm, taskWhere } from '/common.js';

const TYPE_COLOUR = { GoToLocation: '#1f77b4', DeliverObject: '#2ca02c', DeliverMessage: '#9467bd',
                      Telepresence: '#8c564b', MultiObjectDeliver: '#e377c2' };
await requireSignIn();
const chart = document.getElementById('gantt');
const table = document.querySelector('#schedule-table tbody');
const schedules = new Map();
let fleet = [];
let now = 0;

function draw() {
  const robots = [...new Set([...fleet, ...schedules.keys()])].sort();
  const tasks = robots.flatMap(r => (schedules.get(r)?.tasks || []).map(t => ({ ...t, row: r })));
  const from = now - 10 * 60e3;
  let to = now + 60 * 60e3;
  for (const t of tasks) to = Math.max(to, t.planned_end || 0, Math.min(t.window_end, now + 6 * 3600e3));
  const left = 90, rowH = 46, top = 28;
  const width = Math.max(chart.parentElement.clientWidth - 2, 360);
  const span = width - left - 10;
  const x = t => left + ((Math.min(Math.max(t, from), to) - from) / (to - from)) * span;
  const height = top + rowH * Math.max(robots.length, 1) + 10;
  chart.setAttribute('width', width);
  chart.setAttribute('height', height);
  chart.setAttribute('viewBox', `0 0 ${width} ${height}`);
  const parts = [];
  const step = (to - from) > 3 * 3600e3 ? 60 * 60e3 : (to - from) > 3600e3 ? 30 * 60e3 : 10 * 60e3;
  for (let t = Math.ceil(from / step) * step; t <= to; t += step) {
    parts.push(svg('line', { x1: x(t), x2: x(t), y1: top - 6, y2: height - 10, stroke: '#e3e6ec' }));
    parts.push(svg('text', { x: x(t) + 2, y: top - 10, fill: '#5b6475' }, hhmm(t)));
  }
  robots.forEach((r, i) => {
    const y = top + i * rowH;
    parts.push(svg('text', { x: 6, y: y + rowH / 2 + 4, 'font-weight': 700 }, r));
    parts.push(svg('line', { x1: left, x2: width - 10, y1: y + rowH, y2: y + rowH, stroke: '#d7dbe3' }));
  });
  for (const t of tasks) {
    const y = top + robots.indexOf(t.row) * rowH;
    const g = svg('g', { class: 'gantt-task', 'data-task': t.id });
    g.append(svg('rect', { x: x(t.window_start), y: y + 6, width: Math.max(1, x(t.window_end) - x(t.window_start)), height: rowH - 12,
                           fill: TYPE_COLOUR[t.type] || '#888', opacity: 0.15 }));
    if (t.planned_start) {
      g.append(svg('rect', { class: 'planned', x: x(t.planned_start), y: y + 12, width: Math.max(3, x(t.planned_end) - x(t.planned_start)),
                             height: rowH - 24, fill: TYPE_COLOUR[t.type] || '#888', rx: 3 }));
      g.append(svg('text', { x: x(t.planned_start) + 3, y: y + 10, fill: '#1d2330' }, `${t.id} ${t.type === 'MultiObjectDeliver' ? 'stops' : t.to}`));
    }
    g.append(svg('title', {}, `task ${t.id}: ${t.type} ${taskWhere(t)} for ${t.owner}; planned ${hhmm(t.planned_start)}–${hhmm(t.planned_end)}, window ${hhmm(t.window_start)}–${hhmm(t.window_end)}`));
    parts.push(g);
  }
  parts.push(svg('line', { id: 'now-line', x1: x(now), x2: x(now), y1: top - 6, y2: height - 10, stroke: '#d62728', 'stroke-width': 2 }));
  chart.replaceChildren(...parts);
  table.replaceChildren(...tasks.map(t => el('tr', { 'data-task': t.id }, el('td', {}, t.row), el('td', {}, t.id),
    el('td', {}, t.type, ' ', taskWhere(t)), el('td', {}, `${hhmm(t.window_start)}–${hhmm(t.window_end)}`),
    el('td', {}, `${hhmm(t.planned_start)}–${hhmm(t.planned_end)}`), el('td', {}, t.status))));
  if (!tasks.length) table.append(el('tr', {}, el('td', { colspan: 6, class: 'muted' }, 'No tasks planned.')));
}

let pending = false;
const redraw = () => { if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; draw(); }); } };
window.addEventListener('resize', redraw);
live({
  snapshot: d => { now = d.now; fleet = d.fleet; for (const s of d.schedules) schedules.set(s.robot, s); redraw(); },
  schedule: s => { schedules.set(s.robot, s); redraw(); },
  tick: d => { now = d.now; redraw(); },
  poses: d => { if (Math.abs(d.now - now) > 5000) { now = d.now; redraw(); } else now = d.now; },
  server: d => { fleet = d.robots; redraw(); },
});
