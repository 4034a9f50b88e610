// The directing panel, made from the scene's hello (docs/PROTOCOL.md): for each actor this page
// may direct (every actor for a director, its own for a player, none for a viewer) its action
// and script groups with their members as buttons and its numeric properties as sliders; and
// the widgets that scripts show and hide. Every control sends a directive.

export function quote(name) {
  return '"' + name.replaceAll('\\', '\\\\').replaceAll('"', '\\"') + '"';
}

function element(tag, properties = {}, ...children) {
  const e = Object.assign(document.createElement(tag), properties);
  e.append(...children);
  return e;
}

// A slider's range for a property that starts at `value`: 0 to 1 for the usual weights and
// moods, else wide enough to halve or double it either way.
function range(value) {
  if (value >= 0 && value <= 1) return [0, 1];
  const reach = Math.max(1, Math.abs(value) * 2);
  return [value < 0 ? -reach : Math.min(0, -reach / 2), reach];
}

export function createPanel({ cast, widgets, send, onInspect }) {
  const sliders = new Map();  // "actor\nproperty" -> the slider showing it
  const widgetSliders = new Map();  // widget id -> { key, slider } for `my "x"` sliders
  const current = new Map();  // "actor\nproperty" -> the last value a property.set gave

  function propertySlider(actor, name, value) {
    const [low, high] = range(value);
    const input = element('input', { type: 'range', min: low, max: high, step: (high - low) / 100,
                                     value });
    input.setAttribute('aria-label', `${actor} ${name}`);
    const shown = element('span', { className: 'value', textContent: value.toFixed(2) });
    input.oninput = () => { shown.textContent = Number(input.value).toFixed(2); };
    input.onchange = () => send(`${quote(actor)} set my ${quote(name)} to ${input.value}`);
    sliders.set(actor + '\n' + name, { input, shown });
    return element('label', { className: 'property' }, element('span', { textContent: name }),
                   input, shown);
  }

  let mayDirect = () => false;  // whether this page's seat may direct the actor named

  function setScene(hello) {
    cast.textContent = '';
    sliders.clear();
    current.clear();
    mayDirect = (name) => hello.role === 'director' || (hello.role === 'player' && hello.seat === name);
    for (const actor of hello.actors) {
      const you = hello.role === 'player' ? actor.name === hello.seat : actor.player;
      const heading = element('h2', { textContent: actor.name + (you ? ' (you)' : ''),
                                      title: 'inspect ' + actor.name });
      heading.onclick = () => onInspect(actor.name);
      cast.append(heading);
      if (!mayDirect(actor.name)) continue;
      for (const group of actor.groups) {
        if (group.implicit) continue;
        const div = element('div', { className: 'group' },
                            element('b', { textContent: group.name }));
        for (const member of group.members) {
          const button = element('button', { textContent: member });
          button.onclick = () => send(`${quote(actor.name)} ${quote(member)}`);
          div.append(button);
        }
        cast.append(div);
      }
      const numbers = Object.entries(actor.properties);
      for (const [name, value] of numbers) current.set(actor.name + '\n' + name, value);
      if (numbers.length) {
        const div = element('div', { className: 'group' }, element('b', { textContent: 'properties' }));
        for (const [name, value] of numbers) div.append(propertySlider(actor.name, name, value));
        cast.append(div);
      }
    }
    // The widgets showing, as this seat may use them.
    widgets.textContent = '';
    widgetSliders.clear();
    for (const m of [...showing.values()]) showWidget(m);
  }

  // A property.set event: the sliders follow what the scripts (or another page) set.
  function propertySet(m) {
    if (m.argument !== undefined || typeof m.value !== 'number') return;
    const key = m.owner + '\n' + m.property;
    current.set(key, m.value);
    const follow = (slider, widen) => {
      const input = slider.input;
      if (widen && m.value < Number(input.min)) input.min = m.value;
      if (widen && m.value > Number(input.max)) input.max = m.value;
      input.value = m.value;
      if (slider.shown) slider.shown.textContent = m.value.toFixed(2);
    };
    if (sliders.has(key)) follow(sliders.get(key), true);
    for (const w of widgetSliders.values()) if (w.key === key) follow(w.slider, false);
  }

  // Author-defined widgets: what a script shows, bound to a directive for its actor.
  const widgetId = (actor, label) => 'widget-' + encodeURIComponent(actor + '\n' + label);

  const showing = new Map();  // widget id -> its widget.show event, whoever may use it

  function showWidget(m) {
    const id = widgetId(m.actor, m.label);
    showing.set(id, m);
    if (!mayDirect(m.actor)) return;
    document.getElementById(id)?.remove();
    const div = element('div', { className: 'widget', id });
    if (m.widget === 'button') {
      const button = element('button', { textContent: m.label });
      button.onclick = () => send(`${quote(m.actor)} ${m.command}`);
      div.append(button);
    } else if (m.widget === 'slider') {
      const input = element('input', { type: 'range', min: m.low, max: m.high,
                                       step: (m.high - m.low) / 100 });
      input.setAttribute('aria-label', m.label);
      input.onchange = () => send(`${quote(m.actor)} set ${m.property} to ${input.value}`);
      div.append(element('label', { textContent: m.label }, input));
      // A slider for one of its actor's own properties follows it as property sliders do.
      const own = m.property.match(/^my "((?:[^"\\]|\\.)*)"$/);
      if (own) {
        const name = own[1].replace(/\\(.)/g, '$1');
        const key = m.actor + '\n' + name;
        widgetSliders.set(id, { key, slider: { input, shown: null } });
        const value = current.get(key);
        if (value !== undefined) input.value = value;
      }
    } else if (m.widget === 'choice') {
      const select = element('select');
      select.setAttribute('aria-label', m.label);
      for (const option of ['', ...m.options]) select.append(new Option(option, option));
      select.onchange = () => { if (select.value) send(`${quote(m.actor)} ${quote(select.value)}`); };
      div.append(element('label', { textContent: m.label }, select));
    }
    widgets.append(div);
  }

  function hideWidget(m) {
    const id = widgetId(m.actor, m.label);
    showing.delete(id);
    document.getElementById(id)?.remove();
    widgetSliders.delete(id);
  }

  // Every widget showing now (the `widgets` message): the ones shown before and not among them go.
  function setWidgets(list) {
    for (const id of showing.keys()) document.getElementById(id)?.remove();
    showing.clear();
    widgetSliders.clear();
    for (const m of list) showWidget(m);
  }

  return { setScene, propertySet, showWidget, hideWidget, setWidgets };
}
