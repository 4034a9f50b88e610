// The stage in 3D (three.js): each actor's body from its model, posed by the server's frames
// (docs/PROTOCOL.md); a floor, soft shadows, the places labelled, an orbiting camera.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export function createViewer(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFSoftShadowMap;
  container.append(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#dfe6ee');
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
  camera.position.set(0, 2.2, 7);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 1, 0);
  controls.update();

  scene.add(new THREE.HemisphereLight('#ffffff', '#8090a0', 1.2));
  const sun = new THREE.DirectionalLight('#ffffff', 2.2);
  sun.position.set(4, 8, 5);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  sun.shadow.radius = 4;
  Object.assign(sun.shadow.camera, { left: -8, right: 8, top: 8, bottom: -8 });
  scene.add(sun);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(40, 40),
                               new THREE.MeshStandardMaterial({ color: '#c9c3b8', roughness: 0.95 }));
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  scene.add(floor);
  const grid = new THREE.GridHelper(40, 40, '#a8a196', '#b9b2a6');
  grid.position.y = 0.001;
  scene.add(grid);

  let actors = [];  // [{ name, parts: [Object3D], names: [part names], faces }] by actor index
  const pickable = [];  // meshes, each with userData.actor (its actor's name)
  let picked = () => {};

  function label(text, at) {
    const canvas = document.createElement('canvas');
    canvas.width = 256;
    canvas.height = 64;
    const g = canvas.getContext('2d');
    g.font = '28px sans-serif';
    g.fillStyle = '#334';
    g.textAlign = 'center';
    g.fillText(text, 128, 40);
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas) }));
    sprite.scale.set(1.2, 0.3, 1);
    sprite.position.set(at[0], 0.05, at[2]);
    scene.add(sprite);
  }

  function geometry(shape) {
    switch (shape) {
      case 'sphere': case 'face': return new THREE.SphereGeometry(0.5, 24, 16);
      case 'cylinder': return new THREE.CylinderGeometry(0.5, 0.5, 1, 20);
      default: return new THREE.BoxGeometry(1, 1, 1);
    }
  }

  function setScene(hello) {
    for (const place of hello.places) if (place.name !== 'Camera') label(place.name, place.at);
    actors = [];
    pickable.length = 0;
    for (const actor of hello.actors) {
      const parts = [], faces = [];
      for (const part of actor.parts) {
        const joint = new THREE.Object3D();
        joint.matrixAutoUpdate = false;
        const material = new THREE.MeshStandardMaterial({ color: part.color, roughness: 0.6 });
        const mesh = new THREE.Mesh(geometry(part.shape), material);
        mesh.scale.set(...part.size);
        mesh.position.set(...part.center);
        mesh.castShadow = true;
        mesh.userData.actor = actor.name;
        pickable.push(mesh);
        joint.add(mesh);
        if (part.shape === 'face') {
          const dark = new THREE.MeshStandardMaterial({ color: '#302020' });
          const mouth = new THREE.Mesh(new THREE.BoxGeometry(0.08, 0.012, 0.01), dark);
          mouth.position.set(part.center[0], part.center[1] - part.size[1] * 0.22, part.center[2] + part.size[2] * 0.5);
          const eyes = [-1, 1].map((side) => {
            const eye = new THREE.Mesh(new THREE.SphereGeometry(0.016, 12, 8), dark);
            eye.position.set(part.center[0] + side * part.size[0] * 0.2, part.center[1] + part.size[1] * 0.08,
                             part.center[2] + part.size[2] * 0.46);
            joint.add(eye);
            return eye;
          });
          joint.add(mouth);
          faces.push({ mouth, eyes, y: mouth.position.y });
        }
        scene.add(joint);
        parts.push(joint);
      }
      actors[actor.index] = { name: actor.name, parts, names: actor.parts.map((p) => p.name), faces };
    }
  }

  // A pose frame: "IMPV", version, time, then every actor with a body (docs/PROTOCOL.md).
  function setPose(buffer) {
    const view = new DataView(buffer);
    if (view.getUint32(0, true) !== 0x56504d49) return;
    let at = 16;
    const count = view.getUint32(at, true);
    at += 4;
    for (let a = 0; a < count; a++) {
      const index = view.getUint32(at, true), parts = view.getUint32(at + 4, true);
      at += 8;
      const matrices = new Float32Array(buffer.slice(at, at + parts * 64));
      at += parts * 64;
      const deforms = view.getUint32(at, true);
      at += 4;
      const weights = new Float32Array(buffer.slice(at, at + deforms * 4));
      at += deforms * 4;
      const actor = actors[index];
      if (!actor) continue;
      for (let p = 0; p < parts && p < actor.parts.length; p++) {
        actor.parts[p].matrix.fromArray(matrices, p * 16);
        actor.parts[p].matrixWorldNeedsUpdate = true;
      }
      for (const face of actor.faces) {
        const smile = weights[0] ?? 0, blink = weights[1] ?? 0;
        face.mouth.scale.set(1 + 0.35 * smile, 1 + 2 * Math.abs(smile), 1);
        face.mouth.position.y = face.y + 0.012 * smile;
        for (const eye of face.eyes) eye.scale.y = Math.max(0.1, 1 - blink);
      }
    }
  }

  // A click (not a drag of the camera) on an actor's body picks that actor.
  const raycaster = new THREE.Raycaster();
  let down = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const box = renderer.domElement.getBoundingClientRect();
    const at = new THREE.Vector2(((e.clientX - box.left) / box.width) * 2 - 1,
                                 -((e.clientY - box.top) / box.height) * 2 + 1);
    raycaster.setFromCamera(at, camera);
    const hit = raycaster.intersectObjects(pickable, false)[0];
    if (hit) picked(hit.object.userData.actor);
  });

  // Where a part of an actor is on the canvas, in canvas pixels (for tests and tools).
  function project(actorName, partName) {
    const actor = actors.find((a) => a?.name === actorName);
    const p = actor?.names.indexOf(partName);
    if (p === undefined || p < 0) return null;
    const v = new THREE.Vector3().setFromMatrixPosition(actor.parts[p].matrix).project(camera);
    const { width, height } = renderer.domElement;
    return { x: (v.x + 1) / 2 * width, y: (1 - v.y) / 2 * height };
  }
  function partMatrix(actorName, partName) {
    const actor = actors.find((a) => a?.name === actorName);
    const p = actor?.names.indexOf(partName);
    return p === undefined || p < 0 ? null : [...actor.parts[p].matrix.elements];
  }

  let frames = 0;
  function resize() {
    const { clientWidth: w, clientHeight: h } = container;
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = '100%';
    renderer.domElement.style.height = '100%';
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  new ResizeObserver(resize).observe(container);
  resize();
  renderer.setAnimationLoop(() => {
    renderer.render(scene, camera);
    frames++;
  });
  return { setScene, setPose, frames: () => frames, canvas: renderer.domElement, project,
           partMatrix, onPick(callback) { picked = callback; } };
}
