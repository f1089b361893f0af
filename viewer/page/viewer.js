// swarm view: the page's script (an ES module inlined by `swarm view`). three.js comes from
// window.SWARM_THREE (its ES module sources inlined as strings) through blob: URLs, so the page
// needs no network and no server. Data: #swarm-data (written by viewer/src/view_command.cpp):
//   {title, source, agents: [id], t: [s], x: [frame][3*agent] formation-frame metres or null,
//    phases: [{name, t_start, t_end, k, expected_radii, rings}]}
// For tests the page exposes window.swarmView {ready, agents, frames, phases, setTime(t), frame,
// renders, error}.

const view = (window.swarmView = { ready: false, renders: 0, error: null });

function fail(e) {
  view.error = String(e && e.stack ? e.stack : e);
  document.getElementById("error").textContent = "swarm view: " + view.error;
  throw e;
}

async function loadThree() {
  const src = window.SWARM_THREE;
  if (!src) throw new Error("three.js is not inlined in this page");
  const url = (s) => URL.createObjectURL(new Blob([s], { type: "text/javascript" }));
  const core = url(src.core);
  const main = url(src.module.split("'./three.core.js'").join(JSON.stringify(core)));
  const orbit = url(src.orbit.split("'three'").join(JSON.stringify(main)));
  const THREE = await import(main);
  const { OrbitControls } = await import(orbit);
  return { THREE, OrbitControls };
}

// matplotlib's tab10, the colours scripts/plot.py uses for agent i.
const PALETTE = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f,
  0xbcbd22, 0x17becf];

function planeBasis(THREE, k) {
  const n = new THREE.Vector3(k[0], k[1], k[2]);
  if (n.lengthSq() === 0) n.set(0, 0, 1);
  n.normalize();
  const a = [Math.abs(n.x), Math.abs(n.y), Math.abs(n.z)];
  const m = a.indexOf(Math.min(...a));
  const h = new THREE.Vector3(m === 0 ? 1 : 0, m === 1 ? 1 : 0, m === 2 ? 1 : 0);
  const e1 = new THREE.Vector3().crossVectors(n, h).normalize();
  const e2 = new THREE.Vector3().crossVectors(n, e1);
  return [e1, e2];
}

async function main() {
  const data = JSON.parse(document.getElementById("swarm-data").textContent);
  const { THREE, OrbitControls } = await loadThree();
  const N = data.agents.length;
  const F = data.t.length;
  if (F === 0) throw new Error("the run has no frames");
  document.getElementById("title").textContent = data.title;
  document.getElementById("agents").textContent = String(N);
  Object.assign(view, { agents: N, frames: F, phases: data.phases, t: data.t });

  // Scene extent: the largest formation-frame distance, for the camera and the grid.
  let extent = 1;
  for (const p of data.phases) for (const r of p.expected_radii || []) extent = Math.max(extent, r);
  for (let f = 0; f < F; f += Math.max(1, Math.floor(F / 200))) {
    const row = data.x[f];
    for (let i = 0; i < N; ++i) {
      if (row[3 * i] === null) continue;
      extent = Math.max(extent, Math.hypot(row[3 * i], row[3 * i + 1], row[3 * i + 2]));
    }
  }
  extent = Math.min(extent, 1e4);

  const stage = document.getElementById("stage");
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  stage.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const camera = new THREE.PerspectiveCamera(45, 1, extent / 100, extent * 100);
  camera.up.set(0, 0, 1);  // world z up
  camera.position.set(-1.9 * extent, -2.3 * extent, 1.5 * extent);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0, 0);
  controls.update();
  scene.add(new THREE.AmbientLight(0xffffff, 0.7));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(-1, -2, 3);
  scene.add(sun);
  const grid = new THREE.GridHelper(4 * extent, 16, 0xbbbbbb, 0xe4e4e4);
  grid.rotation.x = Math.PI / 2;  // into the x-y plane
  scene.add(grid);
  scene.add(new THREE.AxesHelper(extent * 0.5));

  const radius = Math.max(0.12, extent * 0.035);
  const sphere = new THREE.SphereGeometry(radius, 20, 14);
  const uav = [];
  const trails = [];
  for (let i = 0; i < N; ++i) {
    const colour = PALETTE[data.agents[i] % 10];
    const m = new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({ color: colour, roughness: 0.5 }));
    scene.add(m);
    uav.push(m);
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(3 * F), 3));
    g.setDrawRange(0, 0);
    const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.75 }));
    line.frustumCulled = false;
    scene.add(line);
    trails.push(line);
  }
  const ringGroup = new THREE.Group();
  scene.add(ringGroup);
  let ringPhase = -1;

  const dt = F > 1 ? (data.t[F - 1] - data.t[0]) / (F - 1) : 1;
  const phaseAt = (t) => {
    let p = -1;
    data.phases.forEach((ph, i) => { if (t + 1e-9 >= ph.t_start) p = i; });
    return p;
  };
  function setRings(p) {
    if (p === ringPhase) return;
    ringPhase = p;
    for (const c of [...ringGroup.children]) { ringGroup.remove(c); c.geometry.dispose(); }
    if (p < 0) return;
    const ph = data.phases[p];
    const [e1, e2] = planeBasis(THREE, ph.k || [1, 0, 0]);
    for (const r of ph.expected_radii || []) {
      const pts = [];
      for (let j = 0; j < 128; ++j) {
        const a = (2 * Math.PI * j) / 128;
        pts.push(e1.clone().multiplyScalar(r * Math.cos(a)).add(e2.clone().multiplyScalar(r * Math.sin(a))));
      }
      const loop = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: 0x555555 }));
      ringGroup.add(loop);
    }
  }

  const slider = document.getElementById("slider");
  slider.max = String(F - 1);
  const trailSelect = document.getElementById("trail");
  let frame = 0;
  function setFrame(f) {
    frame = Math.max(0, Math.min(F - 1, Math.round(f)));
    slider.value = String(frame);
    const row = data.x[frame];
    const trailFrames = Math.max(1, Math.round(Number(trailSelect.value) / dt));
    const f0 = Math.max(0, frame - trailFrames);
    for (let i = 0; i < N; ++i) {
      const present = row[3 * i] !== null;
      uav[i].visible = present;
      if (present) uav[i].position.set(row[3 * i], row[3 * i + 1], row[3 * i + 2]);
      const attr = trails[i].geometry.getAttribute("position");
      let n = 0;
      for (let g = f0; g <= frame; ++g) {
        const r = data.x[g];
        if (r[3 * i] === null) continue;
        attr.array[3 * n] = r[3 * i];
        attr.array[3 * n + 1] = r[3 * i + 1];
        attr.array[3 * n + 2] = r[3 * i + 2];
        ++n;
      }
      attr.needsUpdate = true;
      trails[i].geometry.setDrawRange(0, n);
    }
    const t = data.t[frame];
    const p = phaseAt(t);
    setRings(p);
    document.getElementById("time").textContent = "t = " + t.toFixed(2) + " s";
    if (p >= 0) {
      const ph = data.phases[p];
      document.getElementById("phase").textContent =
        "phase " + ph.name + " (" + ph.t_start + "-" + ph.t_end + " s)";
      document.getElementById("rings").textContent = (ph.expected_radii || []).length
        ? "expected radii " + ph.expected_radii.map((r) => r.toFixed(2)).join(", ") + " m" : "";
    }
    const span = data.t[F - 1] - data.t[0] || 1;
    document.getElementById("cursor").style.left = (100 * (t - data.t[0]) / span) + "%";
    view.frame = frame;
    view.time = t;
    view.phase = p;
    draw();
  }
  const frameAt = (t) => {
    let lo = 0, hi = F - 1;  // last frame with time <= t
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (data.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  };

  // Phase timeline: one segment per phase; a click goes to the phase's end.
  const timeline = document.getElementById("timeline");
  const t0 = data.t[0], span = data.t[F - 1] - data.t[0] || 1;
  data.phases.forEach((ph, i) => {
    const b = document.createElement("button");
    b.type = "button";
    const a = Math.max(ph.t_start, t0), z = Math.min(ph.t_end, data.t[F - 1]);
    b.style.width = (100 * Math.max(0, z - a) / span) + "%";
    b.style.background = ["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860"][i % 6];
    b.textContent = ph.name;
    b.title = "phase " + ph.name + ": " + ph.t_start + "-" + ph.t_end + " s (click: its end)";
    b.dataset.tEnd = String(ph.t_end);
    b.addEventListener("click", () => { stop(); setFrame(frameAt(ph.t_end - 1e-6)); });
    timeline.insertBefore(b, document.getElementById("cursor"));
  });

  function resize() {
    const w = stage.clientWidth, h = stage.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    draw();
  }
  function draw() {
    renderer.render(scene, camera);
    view.renders += 1;
  }
  controls.addEventListener("change", draw);
  window.addEventListener("resize", resize);

  // Playback: simulation seconds per wall second = speed.
  let playing = false, last = 0, simT = 0;
  const play = document.getElementById("play");
  const speed = document.getElementById("speed");
  function stop() { playing = false; play.textContent = "Play"; }
  play.addEventListener("click", () => {
    if (playing) { stop(); return; }
    if (frame >= F - 1) setFrame(0);
    playing = true;
    play.textContent = "Pause";
    simT = data.t[frame];
    last = performance.now();
    requestAnimationFrame(tick);
  });
  function tick(now) {
    if (!playing) return;
    simT += ((now - last) / 1000) * Number(speed.value);
    last = now;
    const f = frameAt(simT);
    if (f !== frame) setFrame(f);
    if (frame >= F - 1) { stop(); return; }
    requestAnimationFrame(tick);
  }
  slider.addEventListener("input", () => { stop(); setFrame(Number(slider.value)); });
  trailSelect.addEventListener("change", () => setFrame(frame));

  view.setFrame = setFrame;
  view.setTime = (t) => setFrame(frameAt(t));
  view.frameAt = frameAt;
  resize();
  setFrame(0);
  view.ready = true;
}

main().catch(fail);
