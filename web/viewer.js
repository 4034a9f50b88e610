// The stage in 3D (three.js): each actor's body from its model, posed by the server's frames
// (docs/PROTOCOL.md); a floor, soft shadows, the places labelled, an orbiting camera.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import * as SkeletonUtils from 'three/addons/utils/SkeletonUtils.js';

// A model read from a glTF file (docs/PROTOCOL.md, `mesh`): the server serves the same file at
// /models/…, and its buffers and images beside it; each request carries the page's token.
const token = new URLSearchParams(location.search).get('token') ?? '';
const manager = new THREE.LoadingManager();
manager.setURLModifier((url) => (/^(data|blob):/.test(url) ? url
  : `${url}${url.includes('?') ? '&' : '?'}token=${encodeURIComponent(token)}`));
const gltfLoader = new GLTFLoader(manager);
const gltfs = new Map();  // url -> Promise of the loaded glTF, shared by every actor of the model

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
  sun.shadow.mapSize.set(1024, 1024);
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

  let actors = [];  // by actor index: { name, joints: [Matrix4], shapes, faces, names, bones }
  const pickable = [];  // the instanced meshes, and the meshes of models from files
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
    labels.push(sprite);
  }
  const labels = [];  // the places' names on the floor

  function geometry(shape) {
    switch (shape) {
      case 'sphere': case 'face': return new THREE.SphereGeometry(0.5, 16, 12);
      case 'cylinder': return new THREE.CylinderGeometry(0.5, 0.5, 1, 14);
      default: return new THREE.BoxGeometry(1, 1, 1);
    }
  }

  // Every part of every actor is one instance of a mesh shared by all parts of its shape and
  // colour, so a crowd costs a few draw calls, not one a part. An instance's matrix is its
  // part's joint frame (from the pose frames) times the part's own centre and size.
  const batches = new Map();  // "shape colour" -> { parts: [{ actor, local }], mesh }
  const dark = new THREE.MeshStandardMaterial({ color: '#302020' });
  const face = {
    mouth: new THREE.BoxGeometry(0.08, 0.012, 0.01),
    eye: new THREE.SphereGeometry(0.016, 12, 8),
  };

  function batch(key, make) {
    if (!batches.has(key)) batches.set(key, { make, parts: [], mesh: null });
    return batches.get(key);
  }

  // One instance: which batch, its index there, and its matrix in the joint's frame.
  function instance(key, make, actorName, local) {
    const b = batch(key, make);
    b.parts.push({ actor: actorName, local });
    return { batch: b, index: b.parts.length - 1, local };
  }

  // The scene of a hello; again after a live reload, when the camera stays where the user put it.
  let placed = false;
  function setScene(hello) {
    for (const sprite of labels.splice(0)) {
      scene.remove(sprite);
      sprite.material.map.dispose();
      sprite.material.dispose();
    }
    for (const place of hello.places) if (place.name !== 'Camera') label(place.name, place.at);
    // The audience watches from the scene's "Camera" place (docs/LANGUAGE.md §16), looking at
    // the middle of the cast, a metre up.
    const from = hello.places.find((p) => p.name === 'Camera');
    const cast = hello.actors.filter((a) => a.parts.length && a.at);
    if (from && !placed) {
      placed = true;
      camera.position.set(...from.at);
      const middle = new THREE.Vector3(0, 1, 0);
      if (cast.length) {
        middle.set(0, 0, 0);
        for (const a of cast) middle.add(new THREE.Vector3(...a.at));
        middle.divideScalar(cast.length).add(new THREE.Vector3(0, 1, 0));
      }
      controls.target.copy(middle);
      controls.update();
    }
    for (const b of batches.values()) scene.remove(b.mesh);
    batches.clear();
    pickable.length = 0;
    // After a live reload, each actor that kept its name stays as it stood until the next pose.
    const before = new Map(actors.filter(Boolean).map((a) => [a.name, a]));
    actors = [];
    for (const mesh of meshes.splice(0)) scene.remove(mesh);
    for (const actor of hello.actors) {
      const joints = [], shapes = [], faces = [];
      if (actor.mesh) {
        for (const part of actor.parts) joints.push(new THREE.Matrix4());
        const entry = { name: actor.name, joints, shapes: [], faces, weights: new Float32Array(0),
                        names: actor.parts.map((p) => p.name), bones: null };
        actors[actor.index] = entry;
        dress(entry, actor);
        continue;
      }
      for (const part of actor.parts) {
        const local = new THREE.Matrix4().compose(new THREE.Vector3(...part.center),
                                                  new THREE.Quaternion(),
                                                  new THREE.Vector3(...part.size));
        const shape = part.shape === 'face' ? 'sphere' : part.shape;
        shapes.push(instance(`${shape} ${part.color}`, () => [
          geometry(shape), new THREE.MeshStandardMaterial({ color: part.color, roughness: 0.6 })],
          actor.name, local));
        joints.push(new THREE.Matrix4());
        if (part.shape === 'face') {
          const [cx, cy, cz] = part.center, [sx, sy, sz] = part.size;
          const mouthAt = new THREE.Vector3(cx, cy - sy * 0.22, cz + sz * 0.5);
          const mouth = instance('mouth', () => [face.mouth, dark], actor.name, new THREE.Matrix4());
          const eyes = [-1, 1].map((side) => instance('eye', () => [face.eye, dark], actor.name,
            new THREE.Matrix4().makeTranslation(cx + side * sx * 0.2, cy + sy * 0.08, cz + sz * 0.46)));
          faces.push({ part: joints.length - 1, mouth, mouthAt, eyes });
        }
      }
      actors[actor.index] = { name: actor.name, joints, shapes, faces, weights: new Float32Array(0),
                              names: actor.parts.map((p) => p.name) };
    }
    for (const b of batches.values()) {
      const [shape, material] = b.make();
      b.mesh = new THREE.InstancedMesh(shape, material, b.parts.length);
      b.mesh.castShadow = true;
      b.mesh.frustumCulled = false;  // instances move anywhere; the bounds are not kept
      b.mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      const hidden = new THREE.Matrix4().makeScale(0, 0, 0);  // until the first pose
      for (let i = 0; i < b.parts.length; i++) b.mesh.setMatrixAt(i, hidden);
      scene.add(b.mesh);
      pickable.push(b.mesh);
    }
    for (const actor of actors) {
      const was = actor && before.get(actor.name);
      if (!was) continue;
      let all = true;
      actor.names.forEach((name, p) => {
        const q = was.names.indexOf(name);
        if (q >= 0) actor.joints[p].copy(was.joints[q]); else all = false;
      });
      actor.weights = was.weights;
      if (all) show(actor);
    }
  }

  // An actor of a model with a mesh: a copy of the glTF's scene, each part's node posed by the
  // part's frame. A node keeps its rest rotation and scale, which the part's frame leaves out
  // (motion/model.h): its frame is the part's times `rest`, its rest frame with no translation.
  const meshes = [];  // the copies in the scene
  function dress(entry, actor) {
    if (!gltfs.has(actor.mesh)) gltfs.set(actor.mesh, gltfLoader.loadAsync(actor.mesh));
    gltfs.get(actor.mesh).then((gltf) => {
      if (actors[actor.index] !== entry) return;  // a reload came first
      const copy = SkeletonUtils.clone(gltf.scene);
      const originals = [], copies = [];
      gltf.scene.traverse((o) => originals.push(o));
      copy.traverse((o) => copies.push(o));
      const byNode = new Map();
      originals.forEach((o, i) => {
        const node = gltf.parser.associations.get(o)?.nodes;
        if (node !== undefined) byNode.set(node, copies[i]);
      });
      copy.updateMatrixWorld(true);
      entry.bones = actor.parts.map((part) => {
        const node = byNode.get(part.node);
        if (!node) return null;
        node.matrixWorldAutoUpdate = false;
        return { node, rest: node.matrixWorld.clone().setPosition(0, 0, 0) };
      });
      copy.traverse((o) => {
        if (!o.isMesh) return;
        o.castShadow = true;
        o.frustumCulled = false;  // it moves with its bones, beyond its bounds at rest
        o.userData.actor = actor.name;  // a click on it picks the actor
        pickable.push(o);
      });
      scene.add(copy);
      meshes.push(copy);
      show(entry);
    }, (error) => console.warn(`cannot load ${actor.mesh}: ${error.message ?? error}`));
  }

  const m = new THREE.Matrix4(), scaled = new THREE.Matrix4();
  function place(inst, joint, local) {
    inst.batch.mesh.setMatrixAt(inst.index, m.multiplyMatrices(joint, local));
    inst.batch.mesh.instanceMatrix.needsUpdate = true;
  }

  // A pose frame: "IMPV", version, time, then every actor with a body (docs/PROTOCOL.md).
  function setPose(buffer) {
    const t0 = performance.now();
    pose(buffer);
    scriptMs += performance.now() - t0;
  }
  function pose(buffer) {
    const view = new DataView(buffer);
    if (view.getUint32(0, true) !== 0x56504d49) return;
    let at = 16;
    const count = view.getUint32(at, true);
    at += 4;
    for (let a = 0; a < count; a++) {
      const index = view.getUint32(at, true), parts = view.getUint32(at + 4, true);
      at += 8;
      const matrices = new Float32Array(buffer, at, parts * 16);
      at += parts * 64;
      const deforms = view.getUint32(at, true);
      at += 4;
      const weights = new Float32Array(buffer, at, deforms);
      at += deforms * 4;
      const actor = actors[index];
      if (!actor) continue;
      for (let p = 0; p < parts && p < actor.joints.length; p++) actor.joints[p].fromArray(matrices, p * 16);
      actor.weights = weights;  // a view of this frame: kept until the next
      show(actor);
    }
  }

  // Places an actor's shapes and face at its joints' matrices, with its deformation weights.
  function show(actor) {
    // The humanoid's deformations in model order: SMILE, BLINK, MOUTH (open while speaking).
    const smile = actor.weights[0] ?? 0, blink = actor.weights[1] ?? 0, open = actor.weights[2] ?? 0;
    if (actor.bones) {
      actor.bones.forEach((bone, p) => bone?.node.matrixWorld.multiplyMatrices(actor.joints[p], bone.rest));
      return;
    }
    for (let p = 0; p < actor.shapes.length; p++) place(actor.shapes[p], actor.joints[p], actor.shapes[p].local);
    for (const f of actor.faces) {
      const joint = actor.joints[f.part];
      scaled.makeScale(1 + 0.35 * smile - 0.3 * open, 1 + 2 * Math.abs(smile) + 5 * open, 1)
        .setPosition(f.mouthAt.x, f.mouthAt.y + 0.012 * smile, f.mouthAt.z);
      place(f.mouth, joint, scaled);
      for (const eye of f.eyes) {
        scaled.makeScale(1, Math.max(0.1, 1 - blink), 1).premultiply(eye.local);
        place(eye, joint, scaled);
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
    // A skinned mesh's bounds follow its pose only when asked (three.js keeps the first).
    for (const o of pickable) if (o.isSkinnedMesh) o.computeBoundingSphere();
    const hit = raycaster.intersectObjects(pickable, false)[0];
    if (!hit) return;
    if (hit.object.userData.actor) return picked(hit.object.userData.actor);  // a model's mesh
    const b = [...batches.values()].find((x) => x.mesh === hit.object);
    if (b && hit.instanceId !== undefined) picked(b.parts[hit.instanceId].actor);
  });

  // Where a part of an actor is on the canvas, in canvas pixels (for tests and tools).
  function project(actorName, partName) {
    const actor = actors.find((a) => a?.name === actorName);
    const p = actor?.names.indexOf(partName);
    if (p === undefined || p < 0) return null;
    const v = new THREE.Vector3().setFromMatrixPosition(actor.joints[p]).project(camera);
    const { width, height } = renderer.domElement;
    return { x: (v.x + 1) / 2 * width, y: (1 - v.y) / 2 * height };
  }
  // The world matrix of the glTF node a part of a mesh actor poses, once its file has loaded.
  function nodeMatrix(actorName, partName) {
    const actor = actors.find((a) => a?.name === actorName);
    const p = actor?.names.indexOf(partName);
    const bone = p === undefined || p < 0 ? null : actor.bones?.[p];
    return bone ? [...bone.node.matrixWorld.elements] : null;
  }
  function partMatrix(actorName, partName) {
    const actor = actors.find((a) => a?.name === actorName);
    const p = actor?.names.indexOf(partName);
    return p === undefined || p < 0 ? null : [...actor.joints[p].elements];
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
  // Speech: what an actor says shows in a bubble over its head while the words last.
  const bubbles = new Map();  // actor name -> { sprite, until (ms), joint }
  function say(actorName, text, seconds) {
    const actor = actors.find((a) => a?.name === actorName);
    if (!actor) return;
    bubbles.get(actorName)?.sprite.removeFromParent();
    const canvas = document.createElement('canvas');
    canvas.width = 512;
    const g = canvas.getContext('2d');
    g.font = '26px sans-serif';
    const lines = [];
    for (const word of text.split(/\s+/)) {
      const last = lines.length ? lines[lines.length - 1] : null;
      if (last !== null && g.measureText(`${last} ${word}`).width < canvas.width - 40) {
        lines[lines.length - 1] = `${last} ${word}`;
      } else {
        lines.push(word);
      }
    }
    canvas.height = 32 * lines.length + 28;
    g.fillStyle = 'rgba(255, 255, 255, 0.92)';
    g.strokeStyle = '#8890a0';
    g.lineWidth = 3;
    g.beginPath();
    g.roundRect(2, 2, canvas.width - 4, canvas.height - 4, 18);
    g.fill();
    g.stroke();
    g.font = '26px sans-serif';
    g.fillStyle = '#223';
    lines.forEach((line, i) => g.fillText(line, 20, 40 + 32 * i));
    // The same size on the screen however far the camera is, its bottom over the head.
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas),
                                                               depthTest: false, sizeAttenuation: false }));
    sprite.center.set(0.5, 0);
    sprite.scale.set(0.42, 0.42 * canvas.height / canvas.width, 1);
    sprite.renderOrder = 1;
    scene.add(sprite);
    // Over the highest part (the head), wherever the actor goes.
    let joint = 0;
    actor.joints.forEach((m, p) => { if (m.elements[13] > actor.joints[joint].elements[13]) joint = p; });
    bubbles.set(actorName, { sprite, until: performance.now() + seconds * 1000, actor, joint });
  }
  function placeBubbles(now) {
    for (const [name, b] of bubbles) {
      if (now > b.until) {
        b.sprite.removeFromParent();
        bubbles.delete(name);
        continue;
      }
      const head = b.actor.joints[b.joint].elements;
      b.sprite.position.set(head[12], head[13] + 0.35, head[14]);
    }
  }

  let scriptMs = 0;  // main-thread time spent in setPose and render, summed
  renderer.setAnimationLoop(() => {
    const t0 = performance.now();
    placeBubbles(t0);
    renderer.render(scene, camera);
    scriptMs += performance.now() - t0;
    frames++;
  });
  // What frames cost: draw calls and triangles of the last one, and the main thread's time.
  const stats = () => ({ calls: renderer.info.render.calls, triangles: renderer.info.render.triangles,
                         scriptMs });
  return { setScene, setPose, say, speaking: () => [...bubbles.keys()], frames: () => frames, stats,
           camera: () => camera.position.toArray(),
           canvas: renderer.domElement, project,
           partMatrix, nodeMatrix, onPick(callback) { picked = callback; } };
}
