// Keyboard steering of the actor the user controls (`controlled by user`), like the paper's bat:
// the arrow keys or W A S D walk it forward and back and turn it left and right. Every change is
// a `steer` directive (docs/LANGUAGE.md, "Steering"), so the stage traces it like any other.

import { quote } from '/panel.js';

const walkKeys = { ArrowUp: 'forward', KeyW: 'forward', ArrowDown: 'back', KeyS: 'back' };
const turnKeys = { ArrowLeft: 'left', KeyA: 'left', ArrowRight: 'right', KeyD: 'right' };

export function createSteering(target, send) {
  let actor = null;
  const held = new Set();
  let walking = 'stop', turning = 'straight';

  // The steering the held keys ask for; the newest key of an axis wins.
  function update() {
    let walk = 'stop', turn = 'straight';
    for (const code of held) {
      if (walkKeys[code]) walk = walkKeys[code];
      if (turnKeys[code]) turn = turnKeys[code];
    }
    const commands = [];
    if (walk !== walking) commands.push(`steer ${walk}`);
    if (turn !== turning) commands.push(`steer ${turn}`);
    walking = walk;
    turning = turn;
    if (actor && commands.length) send(`${quote(actor)} ${commands.join(' ')}`);
  }

  const typing = (e) => e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement ||
                        e.target instanceof HTMLTextAreaElement;
  window.addEventListener('keydown', (e) => {
    if (!actor || typing(e) || !(walkKeys[e.code] || turnKeys[e.code])) return;
    e.preventDefault();
    if (e.repeat) return;
    held.delete(e.code);
    held.add(e.code);
    update();
  });
  window.addEventListener('keyup', (e) => {
    if (!held.delete(e.code)) return;
    update();
  });
  window.addEventListener('blur', () => { held.clear(); update(); });
  target.addEventListener('pointerdown', () => target.focus());

  return { setActor(name) { actor = name; }, state: () => ({ walking, turning }) };
}
