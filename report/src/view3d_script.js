// The report's interactive 3D view: floor, obstacles, the object (the replay's pose, with the
// plan's as a ghost), fingertips coloured by mode, arrows for the measured normal and friction
// forces and the friction cones. Needs THREE (three.js) and THREE.OrbitControls, and the data in
// #view3d-data. With #selftest in the URL it moves the slider itself and writes what the canvas
// showed into #view3d-selftest, for the browser test.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('view3d-data').textContent);
  const canvas = document.getElementById('view3d-canvas');
  const slider = document.getElementById('view3d-time');
  const playButton = document.getElementById('view3d-play');
  const speedSelect = document.getElementById('view3d-speed');
  const readout = document.getElementById('view3d-readout');
  const COLORS = {position: 0x2d69e1, force: 0xe13232, object: 0xdeb254, ghost: 0x3caf5f,
                  obstacle: 0x6c7280, floor: 0xc8c6bd, cone: 0x30a050, arrow: 0x202020,
                  friction: 0xd07010};

  const renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true,
                                            preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeceff4);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(-0.4, -0.7, 1.0);
  scene.add(sun);

  const [fieldW, fieldH] = data.field;
  const span = Math.max(fieldW, fieldH);
  const camera = new THREE.PerspectiveCamera(40, 16 / 9, span / 500, span * 10);
  camera.up.set(0, 0, 1);
  camera.position.set(-0.25 * fieldW, -0.55 * fieldH, 0.75 * span);
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.target.set(fieldW / 2, fieldH / 2, 0);
  controls.update();

  const floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(fieldW, fieldH),
                               new THREE.MeshLambertMaterial({color: COLORS.floor}));
  floor.position.set(fieldW / 2, fieldH / 2, 0);
  scene.add(floor);
  const gridPoints = [];
  const step = data.grid;
  for (let x = 0; x <= fieldW + 1e-9; x += step) gridPoints.push(x, 0, 0.01, x, fieldH, 0.01);
  for (let y = 0; y <= fieldH + 1e-9; y += step) gridPoints.push(0, y, 0.01, fieldW, y, 0.01);
  const gridGeometry = new THREE.BufferGeometry();
  gridGeometry.setAttribute('position', new THREE.Float32BufferAttribute(gridPoints, 3));
  scene.add(new THREE.LineSegments(gridGeometry,
                                   new THREE.LineBasicMaterial({color: 0x9a988f})));

  // A solid from its faces, each a fan of triangles: flat-shaded, as the snapshots are.
  function solid(faces, color, opacity) {
    const positions = [];
    for (const corners of faces) {
      for (let i = 1; i + 1 < corners.length; ++i) {
        positions.push(...corners[0], ...corners[i], ...corners[i + 1]);
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.computeVertexNormals();
    const material = new THREE.MeshLambertMaterial({color: color, transparent: opacity < 1,
                                                    opacity: opacity, depthWrite: opacity >= 1});
    const mesh = new THREE.Mesh(geometry, material);
    mesh.rotation.order = 'ZYX';
    scene.add(mesh);
    return mesh;
  }
  for (const faces of data.obstacles) solid(faces, COLORS.obstacle, 1.0);
  const object = solid(data.faces, COLORS.object, 1.0);
  const ghost = solid(data.faces, COLORS.ghost, 0.3);

  const path = new THREE.BufferGeometry();
  path.setAttribute('position', new THREE.Float32BufferAttribute(
      data.planned.flatMap(([x, y]) => [x, y, 0.03]), 3));
  scene.add(new THREE.Line(path, new THREE.LineBasicMaterial({color: 0x2360cd})));

  const coneHeight = 2.5 * data.radius;
  const coneRadius = coneHeight * data.mu;
  const fingers = data.fingers.length === 0 ? [] : data.fingers[0].map(() => {
    const sphere = new THREE.Mesh(new THREE.SphereBufferGeometry(data.radius, 24, 16),
                                  new THREE.MeshLambertMaterial({color: COLORS.position,
                                                                 transparent: true}));
    // The friction cone opens out of the face around the normal: the fingertip's force must
    // stay inside it.
    const cone = new THREE.Mesh(
        new THREE.ConeBufferGeometry(coneRadius, coneHeight, 24, 1, true),
        new THREE.MeshBasicMaterial({color: COLORS.cone, transparent: true, opacity: 0.25,
                                     side: THREE.DoubleSide, depthWrite: false}));
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, -1), new THREE.Vector3(),
                                        1, COLORS.arrow);
    const friction = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(),
                                           1, COLORS.friction);
    scene.add(sphere, cone, arrow, friction);
    return {sphere, cone, arrow, friction};
  });

  const up = new THREE.Vector3(0, 1, 0);
  function show(index) {
    const [x, y, z, roll, pitch, yaw] = data.object[index];
    object.position.set(x, y, z);
    object.rotation.set(roll, pitch, yaw);
    const [px, py, pyaw] = data.planned[index];
    ghost.position.set(px, py, 0);
    ghost.rotation.set(0, 0, pyaw);
    const lines = [];
    data.fingers[index].forEach((f, slot) => {
      const [mode, onFace, cx, cy, cz, nx, ny, nz, normal, tangential, fx, fy, fz] = f;
      const view = fingers[slot];
      const frictionForce = new THREE.Vector3(fx, fy, fz);
      view.sphere.visible = mode !== 0;
      view.cone.visible = mode !== 0 && onFace === 1;
      view.arrow.visible = mode !== 0 && normal > 0;
      view.friction.visible = mode !== 0 && frictionForce.length() > 1e-6;
      if (mode === 0) return;
      view.sphere.position.set(cx, cy, cz);
      view.sphere.material.color.setHex(mode === 2 ? COLORS.force : COLORS.position);
      view.sphere.material.opacity = onFace === 1 ? 1.0 : 0.45;
      const n = new THREE.Vector3(nx, ny, nz);
      const contact = new THREE.Vector3(cx, cy, cz).addScaledVector(n, -data.radius);
      // Apex at the contact point, opening outwards along the face normal.
      view.cone.position.copy(contact).addScaledVector(n, coneHeight / 2);
      view.cone.quaternion.setFromUnitVectors(up, n.clone().negate());
      if (normal > 0) {
        // The force on the object, into the face; 4 finger radii at the scene's largest force.
        const length = Math.max(0.05, 4 * data.radius * normal / data.max_force);
        view.arrow.position.copy(contact).addScaledVector(n, length);
        view.arrow.setDirection(n.clone().negate());
        view.arrow.setLength(length, 0.25 * length, 0.15 * length);
      }
      if (view.friction.visible) {
        // Along the face, from the contact point, on the normal arrow's scale: with the normal
        // arrow it spans the force, which the cone must contain.
        const length = Math.max(0.05, 4 * data.radius * frictionForce.length() / data.max_force);
        view.friction.position.copy(contact);
        view.friction.setDirection(frictionForce.clone().normalize());
        view.friction.setLength(length, 0.25 * length, 0.15 * length);
      }
      const use = normal > 0 && data.mu > 0 ? tangential / (data.mu * normal) : 0;
      view.cone.material.color.setHSL(0.33 * Math.max(0, 1 - use), 0.7, 0.45);
      lines.push('finger ' + slot + ' ' + (mode === 2 ? 'force' : 'position') + ': N ' +
                 normal.toFixed(1) + (data.replayed ? ', friction ' + tangential.toFixed(1) +
                                      ' (' + (100 * use).toFixed(0) + '% of mu N)' : ''));
    });
    const t = data.times[index];
    const segment = data.segments.find(s => t >= s[0] && t <= s[1]);
    readout.textContent = 't = ' + t.toFixed(2) + ' s' + (segment ? ', ' + segment[2] : '') +
                          (lines.length ? '; ' + lines.join('; ') : '');
    renderer.render(scene, camera);
  }

  function resize() {
    const width = canvas.clientWidth || 960;
    const height = Math.round(width * 9 / 16);
    renderer.setSize(width, height, false);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
  }
  resize();
  window.addEventListener('resize', () => { resize(); show(+slider.value); });
  controls.addEventListener('change', () => show(+slider.value));
  slider.max = String(data.times.length - 1);
  slider.addEventListener('input', () => show(+slider.value));

  let playing = false;
  let last = null;
  let clock = 0;
  function tick(now) {
    if (!playing) return;
    if (last !== null) clock += (now - last) / 1000 * (+speedSelect.value);
    last = now;
    let index = +slider.value;
    while (index < data.times.length - 1 && data.times[index + 1] <= clock) index++;
    slider.value = String(index);
    show(index);
    if (index >= data.times.length - 1) { playing = false; playButton.textContent = 'play'; }
    else requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', () => {
    playing = !playing;
    playButton.textContent = playing ? 'pause' : 'play';
    if (!playing) return;
    if (+slider.value >= data.times.length - 1) slider.value = '0';
    clock = data.times[+slider.value];
    last = null;
    requestAnimationFrame(tick);
  });

  // Segment marks under the slider: regrasps stand out.
  const marks = document.getElementById('view3d-marks');
  const total = data.times[data.times.length - 1] || 1;
  for (const [start, end, kind] of data.segments) {
    const mark = document.createElement('span');
    mark.className = 'mark ' + kind;
    mark.style.left = (100 * start / total) + '%';
    mark.style.width = Math.max(0.2, 100 * (end - start) / total) + '%';
    mark.title = kind + ' ' + start.toFixed(1) + '-' + end.toFixed(1) + ' s';
    marks.appendChild(mark);
  }
  show(0);

  if (window.location.hash === '#selftest') {
    const gl = renderer.getContext();
    const pixels = () => {
      const w = gl.drawingBufferWidth;
      const h = gl.drawingBufferHeight;
      const buffer = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buffer);
      return buffer;
    };
    const first = pixels();
    slider.value = slider.max;
    slider.dispatchEvent(new Event('input'));
    const second = pixels();
    let changed = 0;
    const colours = new Set();
    for (let i = 0; i < first.length; i += 4) {
      if (first[i] !== second[i] || first[i + 1] !== second[i + 1] || first[i + 2] !== second[i + 2]) changed++;
      if (i % 64 === 0) colours.add((second[i] << 16) | (second[i + 1] << 8) | second[i + 2]);
    }
    document.getElementById('view3d-selftest').textContent =
        'selftest frames=' + data.times.length + ' changed_pixels=' + changed +
        ' colours=' + colours.size;
  }
})();
