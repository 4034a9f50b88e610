// The inspector for one actor: the running script of every script group and its current clause,
// every action group's weights as bars, the actor's properties, its last decisions (candidates,
// weights, the pick), and a live plot of chosen DOFs and the action weights over the last
// seconds. It shows the server's inspect messages (docs/PROTOCOL.md) and the choice events.

const kSeconds = 10;     // the plot's window
const kDecisions = 8;    // decisions kept per actor
const kAutoDofs = 3;     // DOFs plotted until the user picks some
const colours = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b',
                 '#e377c2'];

function element(tag, properties = {}, ...children) {
  const e = Object.assign(document.createElement(tag), properties);
  e.append(...children);
  return e;
}

function format(value) {
  if (typeof value === 'number') return Number.isInteger(value) ? String(value) : value.toFixed(3);
  if (Array.isArray(value)) return value.map((v) => v.toFixed(2)).join(' ');
  return value === null ? '—' : String(value);
}

export function createInspector(root, { request }) {
  let actor = null;
  let history = [];           // [{ t, dofs, weights: { action: w } }] within the window
  let chosen = null;          // DOFs the user picked, or null: the liveliest ones
  const decisions = new Map();  // actor -> [choice events], newest first

  const title = element('h2');
  const scripts = element('table', { className: 'scripts' });
  const weights = element('div', { className: 'weights' });
  const properties = element('table', { className: 'properties' });
  const choices = element('table', { className: 'decisions' });
  const canvas = element('canvas', { className: 'plot', width: 600, height: 220 });
  const picker = element('select', { multiple: true, size: 4, title: 'DOFs to plot' });
  picker.setAttribute('aria-label', 'DOFs to plot');
  picker.onchange = () => {
    const picked = [...picker.selectedOptions].map((o) => o.value);
    chosen = picked.length ? picked : null;
  };
  const legend = element('div', { className: 'legend' });
  root.append(title, element('h3', { textContent: 'scripts' }), scripts,
              element('h3', { textContent: 'actions' }), weights,
              element('h3', { textContent: 'last decisions' }), choices,
              element('h3', { textContent: 'plot' }), canvas, legend, picker,
              element('h3', { textContent: 'properties' }), properties);

  function inspect(name) {
    actor = name;
    history = [];
    chosen = null;
    picker.textContent = '';
    title.textContent = `Inspector: ${name}`;
    request({ type: 'inspect', actor: name });
    showDecisions();
  }

  function showScripts(m) {
    scripts.textContent = '';
    scripts.append(element('tr', {}, ...['group', 'script', 'clause'].map(
      (h) => element('th', { textContent: h }))));
    for (const s of m.scripts) {
      const clause = s.script === null ? '' :
        `${s.clause + 1} of ${s.clauses}` + (s.text ? `: ${s.text}` : '');
      const where = s.file ? `${s.file}:${s.line}` : '';
      scripts.append(element('tr', {}, element('td', { textContent: s.group }),
                             element('td', { textContent: s.script ?? '(idle)' }),
                             element('td', { textContent: clause, title: where })));
    }
  }

  function showWeights(m) {
    weights.textContent = '';
    for (const group of m.actions) {
      const div = element('div', { className: 'group' }, element('b', { textContent: group.group }));
      for (const [action, w] of Object.entries(group.weights)) {
        const bar = element('span', { className: 'bar' });
        bar.style.width = `${Math.round(w * 100)}%`;
        div.append(element('div', { className: 'weight', title: `${action}: ${w.toFixed(3)}` },
                           element('span', { className: 'name', textContent: action }),
                           element('span', { className: 'track' }, bar),
                           element('span', { className: 'value', textContent: w.toFixed(2) })));
      }
      weights.append(div);
    }
  }

  function showProperties(m) {
    properties.textContent = '';
    if (m.location) {
      properties.append(element('tr', { className: 'where' }, element('td', { textContent: 'location' }),
                                element('td', { textContent: format(m.location) })),
                        element('tr', { className: 'where' }, element('td', { textContent: 'heading' }),
                                element('td', { textContent: `${m.heading.toFixed(0)}°` })));
    }
    for (const [name, value] of Object.entries(m.properties)) {
      properties.append(element('tr', {}, element('td', { textContent: name }),
                                element('td', { textContent: format(value) })));
    }
  }

  function showDecisions() {
    choices.textContent = '';
    choices.append(element('tr', {}, ...['t', 'rule', 'candidates (weight)', 'picked'].map(
      (h) => element('th', { textContent: h }))));
    for (const c of decisions.get(actor) ?? []) {
      const candidates = element('td');
      c.candidates.forEach((name, i) => {
        const span = element('span', { className: name === c.picked ? 'picked' : '',
                                       textContent: `${name} (${format(c.weights[i])})` });
        if (i) candidates.append(', ');
        candidates.append(span);
      });
      choices.append(element('tr', {}, element('td', { textContent: c.t.toFixed(1) }),
                             element('td', { textContent: c.rule ?? '—' }), candidates,
                             element('td', { textContent: c.picked })));
    }
  }

  // A choice event of any actor: kept, and shown when it is the inspected actor's.
  function choice(m) {
    const list = decisions.get(m.actor) ?? [];
    list.unshift(m);
    list.length = Math.min(list.length, kDecisions);
    decisions.set(m.actor, list);
    if (m.actor === actor) showDecisions();
  }

  function record(m) {
    const w = {};
    for (const group of m.actions) Object.assign(w, group.weights);
    history.push({ t: m.t, dofs: m.dofs, weights: w });
    while (history.length && history[0].t < m.t - kSeconds) history.shift();
    const known = new Set([...picker.options].map((o) => o.value));
    for (const name of Object.keys(m.dofs)) {
      if (!known.has(name)) picker.append(new Option(name, name));
    }
  }

  // The DOFs to plot: the user's, or those that moved most over the window.
  function plotted() {
    if (chosen) return chosen;
    const spread = new Map();
    for (const h of history) {
      for (const [name, v] of Object.entries(h.dofs)) {
        const s = spread.get(name) ?? [v, v];
        spread.set(name, [Math.min(s[0], v), Math.max(s[1], v)]);
      }
    }
    return [...spread.entries()].sort((a, b) => (b[1][1] - b[1][0]) - (a[1][1] - a[1][0]))
      .slice(0, kAutoDofs).map(([name]) => name);
  }

  function draw() {
    const g = canvas.getContext('2d');
    const { width, height } = canvas;
    g.clearRect(0, 0, width, height);
    if (history.length < 2) return;
    const t1 = history[history.length - 1].t, t0 = t1 - kSeconds;
    const x = (t) => ((t - t0) / kSeconds) * (width - 40) + 36;
    const half = (height - 24) / 2;
    const dofs = plotted();
    let low = Infinity, high = -Infinity;
    for (const h of history) for (const d of dofs) {
      const v = h.dofs[d];
      if (v !== undefined) { low = Math.min(low, v); high = Math.max(high, v); }
    }
    if (!Number.isFinite(low)) { low = 0; high = 0; }  // no DOF to plot yet
    if (!(high > low)) { low -= 1; high += 1; }
    const lines = (top, h, names, value, lo, hi) => names.forEach((name, i) => {
      g.strokeStyle = colours[i % colours.length];
      g.beginPath();
      let started = false;
      for (const s of history) {
        const v = value(s, name);
        if (v === undefined) continue;
        const y = top + h - ((v - lo) / (hi - lo)) * h;
        if (started) g.lineTo(x(s.t), y); else g.moveTo(x(s.t), y);
        started = true;
      }
      g.stroke();
    });
    g.fillStyle = '#667';
    g.font = '11px sans-serif';
    g.fillText(high.toFixed(0) + '°', 2, 14);
    g.fillText(low.toFixed(0) + '°', 2, half + 4);
    g.fillText('1', 2, half + 26);
    g.fillText('0', 2, 2 * half + 16);
    g.strokeStyle = '#ccd';
    g.strokeRect(36, 4, width - 40, half);
    g.strokeRect(36, half + 16, width - 40, half);
    g.lineWidth = 1.5;
    lines(4, half, dofs, (s, name) => s.dofs[name], low, high);
    const moving = Object.keys(history[history.length - 1].weights)
      .filter((a) => history.some((s) => s.weights[a] > 0.001));
    lines(half + 16, half, moving, (s, name) => s.weights[name], 0, 1);
    g.lineWidth = 1;
    legend.textContent = '';
    const key = (names) => names.map((name, i) => {
      const span = element('span', { textContent: name });
      span.style.color = colours[i % colours.length];
      return span;
    });
    legend.append(element('div', {}, 'DOFs: ', ...key(dofs)),
                  element('div', {}, 'weights: ', ...key(moving)));
  }

  // An inspect message from the server.
  function update(m) {
    if (m.actor !== actor) return;
    showScripts(m);
    showWeights(m);
    showProperties(m);
    record(m);
    draw();
  }

  return { inspect, update, choice, actor: () => actor, history: () => history };
}
