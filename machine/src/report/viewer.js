// The report's 3-D deviation map on a 2-D canvas (no network, no library). The colour map,
// the view presets and the fit to the canvas are those documented in machine::report.
(function () {
  "use strict";
  var errors = [];
  window.addEventListener("error", function (e) { errors.push(String(e.message)); });
  var D = JSON.parse(document.getElementById("report-data").textContent);
  var canvas = document.getElementById("view");
  var W = canvas.clientWidth || canvas.width, H = canvas.clientHeight || canvas.height;
  var dpr = window.devicePixelRatio || 1;
  canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
  // WebGL when the browser has it (and #renderer=canvas does not ask otherwise), else 2-D.
  var forced = /renderer=(\w+)/.exec(location.hash), ctx = null, glr = null, glNote = null;

  var BLUE = [33, 102, 172], WHITE = [247, 247, 247], RED = [178, 24, 43];
  var L = Math.max(Math.abs(D.deviation_min), Math.abs(D.deviation_max));
  function color(d) {
    var t = L > 0 ? d / L : 0;
    t = Math.max(-1, Math.min(1, t));
    var e = t < 0 ? BLUE : RED, a = Math.abs(t), c = [];
    for (var k = 0; k < 3; k++) c.push(Math.round(WHITE[k] + (e[k] - WHITE[k]) * a));
    return c;
  }
  function css(c) { return "rgb(" + c[0] + "," + c[1] + "," + c[2] + ")"; }

  // Geometry: triangles with model-frame centroids and unit normals, points with colours.
  // The outliers of a robust fit follow the points, drawn grey (they are not in the colour
  // scale).
  var O = D.outliers || { xyz: [], deviation: [], face: [] }, nin = D.points.deviation.length;
  var P = {
    xyz: D.points.xyz.concat(O.xyz), deviation: D.points.deviation.concat(O.deviation),
    face: D.points.face.concat(O.face), index: D.points.index.concat(O.deviation.map(function () { return -1; }))
  };
  var np = P.deviation.length, GREY = [150, 150, 150];
  function pointColor(i) { return i < nin ? color(P.deviation[i]) : GREY; }
  var pcolor = new Array(np);
  for (var i = 0; i < np; i++) pcolor[i] = css(pointColor(i));
  var tris = [];
  D.meshes.forEach(function (m, f) {
    var v = m.vertices, t = m.triangles;
    for (var k = 0; k < t.length; k += 3) {
      var a = 3 * t[k], b = 3 * t[k + 1], c = 3 * t[k + 2];
      var ux = v[b] - v[a], uy = v[b + 1] - v[a + 1], uz = v[b + 2] - v[a + 2];
      var wx = v[c] - v[a], wy = v[c + 1] - v[a + 1], wz = v[c + 2] - v[a + 2];
      var nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
      var nn = Math.hypot(nx, ny, nz);
      if (!(nn > 0)) continue;
      tris.push({ f: f, a: a, b: b, c: c, v: v, n: [nx / nn, ny / nn, nz / nn],
        m: [(v[a] + v[b] + v[c]) / 3, (v[a + 1] + v[b + 1] + v[c + 1]) / 3, (v[a + 2] + v[b + 2] + v[c + 2]) / 3] });
    }
  });
  // The B-rep edges: polylines in the model frame, drawn as segments.
  var segs = [];
  (D.edges || []).forEach(function (l) {
    for (var k = 0; k + 5 < l.length; k += 3) {
      segs.push({ v: l, a: k, m: [(l[k] + l[k + 3]) / 2, (l[k + 1] + l[k + 4]) / 2, (l[k + 2] + l[k + 5]) / 2] });
    }
  });
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(x, y, z) {
    lo[0] = Math.min(lo[0], x); lo[1] = Math.min(lo[1], y); lo[2] = Math.min(lo[2], z);
    hi[0] = Math.max(hi[0], x); hi[1] = Math.max(hi[1], y); hi[2] = Math.max(hi[2], z);
  }
  tris.forEach(function (t) {
    [t.a, t.b, t.c].forEach(function (a) { grow(t.v[a], t.v[a + 1], t.v[a + 2]); });
  });
  for (i = 0; i < np; i++) grow(P.xyz[3 * i], P.xyz[3 * i + 1], P.xyz[3 * i + 2]);
  if (!(lo[0] <= hi[0])) { lo = [0, 0, 0]; hi = [0, 0, 0]; }
  var C = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
  var R = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;

  // The camera: right, up, out (toward the viewer), a zoom factor and a pan in pixels.
  var S3 = Math.sqrt(3), S2 = Math.sqrt(2), S6 = Math.sqrt(6);
  var PRESETS = {
    top: { r: [1, 0, 0], u: [0, 1, 0] },
    front: { r: [1, 0, 0], u: [0, 0, 1] },
    iso: { r: [1 / S2, 1 / S2, 0], u: [-1 / S6, 1 / S6, 2 / S6] }
  };
  var cam = null;
  // #hidden=show draws the points behind the part too (a checkbox toggles it).
  var hideOccluded = !/hidden=show/.test(location.hash);
  // The extents of everything drawn along a direction, from the centre: for the fit.
  function extent(a) {
    var e = 0, k;
    tris.forEach(function (t) {
      [t.a, t.b, t.c].forEach(function (q) { e = Math.max(e, Math.abs((t.v[q] - C[0]) * a[0] + (t.v[q + 1] - C[1]) * a[1] + (t.v[q + 2] - C[2]) * a[2])); });
    });
    for (k = 0; k < np; k++) e = Math.max(e, Math.abs((P.xyz[3 * k] - C[0]) * a[0] + (P.xyz[3 * k + 1] - C[1]) * a[1] + (P.xyz[3 * k + 2] - C[2]) * a[2]));
    return e > 0 ? e : R;
  }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function preset(name) {
    var p = PRESETS[name] || PRESETS.iso;
    cam = { name: PRESETS[name] ? name : "iso", r: p.r.slice(), u: p.u.slice(), o: cross(p.r, p.u), zoom: 1, px: 0, py: 0 };
    // The fit: what is drawn fills 90 % of the canvas along its limiting direction.
    cam.fit = 0.9 * Math.min(W / (2 * extent(cam.r)), H / (2 * extent(cam.u)));
    draw();
  }
  function rotate(v, axis, ang) {
    var c = Math.cos(ang), s = Math.sin(ang), k = axis, d = dot(k, v), x = cross(k, v);
    return [v[0] * c + x[0] * s + k[0] * d * (1 - c), v[1] * c + x[1] * s + k[1] * d * (1 - c), v[2] * c + x[2] * s + k[2] * d * (1 - c)];
  }
  function turn(axis, ang) { cam.r = rotate(cam.r, axis, ang); cam.u = rotate(cam.u, axis, ang); cam.o = cross(cam.r, cam.u); }

  var screen = new Float64Array(2 * np), depth = new Float64Array(np), hidden = new Uint8Array(np), stats = {}, extra = {};
  // A key light from the viewer's upper left (fixed to the camera): faces of different
  // orientation take different greys in every view (a headlight greys the isometric view's
  // top, walls and floor alike).
  function light(r, u, o) {
    var l = [-0.35 * r[0] + 0.5 * u[0] + 0.8 * o[0], -0.35 * r[1] + 0.5 * u[1] + 0.8 * o[1], -0.35 * r[2] + 0.5 * u[2] + 0.8 * o[2]];
    var n = Math.hypot(l[0], l[1], l[2]);
    return [l[0] / n, l[1] / n, l[2] / n];
  }
  function shade(n, l) { return Math.round(205 * (0.3 + 0.7 * Math.abs(dot(n, l)))); }
  // Points behind the part: a point is hidden when a face covers it on screen more than a
  // hundredth of the part's size nearer the viewer (deviations are far smaller, so the points
  // on a face are never hidden by it). Triangles are binned by their screen boxes.
  function occlusion(s, cx, cy, r, u, o) {
    var B = 64, bins = new Array(B * B), eps = 0.01 * R, count = 0, k, i;
    hidden.fill(0);
    if (!hideOccluded) return 0;
    var tx = [], ty = [], tz = [];
    function px(v, a) { return cx + s * ((v[a] - C[0]) * r[0] + (v[a + 1] - C[1]) * r[1] + (v[a + 2] - C[2]) * r[2]); }
    function py(v, a) { return cy - s * ((v[a] - C[0]) * u[0] + (v[a + 1] - C[1]) * u[1] + (v[a + 2] - C[2]) * u[2]); }
    function pz(v, a) { return (v[a] - C[0]) * o[0] + (v[a + 1] - C[1]) * o[1] + (v[a + 2] - C[2]) * o[2]; }
    tris.forEach(function (t, j) {
      var xs = [px(t.v, t.a), px(t.v, t.b), px(t.v, t.c)], ys = [py(t.v, t.a), py(t.v, t.b), py(t.v, t.c)];
      tx.push(xs); ty.push(ys); tz.push([pz(t.v, t.a), pz(t.v, t.b), pz(t.v, t.c)]);
      var x0 = Math.max(0, Math.floor(Math.min.apply(null, xs) / W * B)), x1 = Math.min(B - 1, Math.floor(Math.max.apply(null, xs) / W * B));
      var y0 = Math.max(0, Math.floor(Math.min.apply(null, ys) / H * B)), y1 = Math.min(B - 1, Math.floor(Math.max.apply(null, ys) / H * B));
      for (var bx = x0; bx <= x1; bx++) for (var by = y0; by <= y1; by++) (bins[by * B + bx] = bins[by * B + bx] || []).push(j);
    });
    for (i = 0; i < np; i++) {
      var x = screen[2 * i], y = screen[2 * i + 1];
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      var list = bins[Math.floor(y / H * B) * B + Math.floor(x / W * B)] || [];
      for (k = 0; k < list.length; k++) {
        var j = list[k], X = tx[j], Y = ty[j], Z = tz[j];
        var det = (Y[1] - Y[2]) * (X[0] - X[2]) + (X[2] - X[1]) * (Y[0] - Y[2]);
        if (Math.abs(det) < 1e-9) continue;
        var l1 = ((Y[1] - Y[2]) * (x - X[2]) + (X[2] - X[1]) * (y - Y[2])) / det;
        var l2 = ((Y[2] - Y[0]) * (x - X[2]) + (X[0] - X[2]) * (y - Y[2])) / det, l3 = 1 - l1 - l2;
        if (l1 < 0 || l2 < 0 || l3 < 0) continue;
        if (l1 * Z[0] + l2 * Z[1] + l3 * Z[2] > depth[i] + eps) { hidden[i] = 1; count++; break; }
      }
    }
    return count;
  }

  // The 2-D canvas: faces painted far to near, then the points, nearest last.
  function draw2d(s, cx, cy, r, u, o) {
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
    var lt = light(r, u, o), lift = 1e-3 * R;
    // Faces and edges far to near; an edge a little nearer than the faces it bounds.
    var order = tris.map(function (t, k) { return [dot(t.m, o), k]; });
    segs.forEach(function (e, k) { order.push([dot(e.m, o) + lift, -1 - k]); });
    order.sort(function (a, b) { return a[0] - b[0]; });
    function sx(v, a) { return cx + s * ((v[a] - C[0]) * r[0] + (v[a + 1] - C[1]) * r[1] + (v[a + 2] - C[2]) * r[2]); }
    function sy(v, a) { return cy - s * ((v[a] - C[0]) * u[0] + (v[a + 1] - C[1]) * u[1] + (v[a + 2] - C[2]) * u[2]); }
    var faceDrawn = {}, nt = 0;
    for (var k = 0; k < order.length; k++) {
      if (order[k][1] < 0) {
        var e = segs[-1 - order[k][1]];
        ctx.strokeStyle = "#2a2a2a"; ctx.lineWidth = 1.2;
        ctx.beginPath(); ctx.moveTo(sx(e.v, e.a), sy(e.v, e.a)); ctx.lineTo(sx(e.v, e.a + 3), sy(e.v, e.a + 3)); ctx.stroke();
        ctx.lineWidth = 1;
        continue;
      }
      nt++;
      var t = tris[order[k][1]], g = shade(t.n, lt);
      faceDrawn[t.f] = true;
      ctx.fillStyle = ctx.strokeStyle = "rgb(" + g + "," + g + "," + (g + 8) + ")";
      ctx.beginPath();
      ctx.moveTo(sx(t.v, t.a), sy(t.v, t.a)); ctx.lineTo(sx(t.v, t.b), sy(t.v, t.b)); ctx.lineTo(sx(t.v, t.c), sy(t.v, t.c));
      ctx.closePath(); ctx.fill(); ctx.stroke();
    }
    var pd = [];
    for (var i = 0; i < np; i++) if (!hidden[i]) pd.push(i);
    pd.sort(function (a, b) { return depth[a] - depth[b]; });
    for (k = 0; k < pd.length; k++) {
      i = pd[k];
      if (i >= nin) {
        // An outlier: small, grey, no outline (the measured points stay readable over them).
        ctx.fillStyle = pcolor[i];
        ctx.fillRect(screen[2 * i] - 1.5, screen[2 * i + 1] - 1.5, 3, 3);
        continue;
      }
      ctx.fillStyle = "#404040";
      ctx.fillRect(screen[2 * i] - 3.5, screen[2 * i + 1] - 3.5, 7, 7);
      ctx.fillStyle = pcolor[i];
      ctx.fillRect(screen[2 * i] - 2.5, screen[2 * i + 1] - 2.5, 5, 5);
    }
    return { points: pd.length, triangles: nt, faces: Object.keys(faceDrawn).length };
  }

  // WebGL: the same picture (flat-shaded faces with a depth buffer, then the points over them,
  // nearest on top), coordinates relative to the box centre.
  function makeGL(gl) {
    function program(vs, fs) {
      var p = gl.createProgram();
      [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]].forEach(function (x) {
        var sh = gl.createShader(x[0]); gl.shaderSource(sh, x[1]); gl.compileShader(sh);
        if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(sh));
        gl.attachShader(p, sh);
      });
      gl.linkProgram(p);
      if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
      return p;
    }
    var common = "uniform vec3 r, u, o; uniform vec2 halfsize, pan; uniform float s, depth; attribute vec3 p;" +
      "vec4 place() { return vec4((s * dot(p, r) + pan.x) / halfsize.x, (s * dot(p, u) - pan.y) / halfsize.y, -dot(p, o) / depth, 1.0); }";
    var faces = program(common + "uniform vec3 l; attribute vec3 n; varying float g; void main() { gl_Position = place(); g = floor(205.0 * (0.3 + 0.7 * abs(dot(n, l))) + 0.5); }",
      "precision mediump float; varying float g; void main() { gl_FragColor = vec4(g / 255.0, g / 255.0, (g + 8.0) / 255.0, 1.0); }");
    var dots = program(common + "uniform float size; attribute vec3 c; varying vec3 col; void main() { gl_Position = place(); gl_PointSize = size; col = c; }",
      "precision mediump float; varying vec3 col; void main() { vec2 q = abs(gl_PointCoord - 0.5) * 7.0; gl_FragColor = max(q.x, q.y) > 2.5 ? vec4(0.251, 0.251, 0.251, 1.0) : vec4(col, 1.0); }");
    var lines = program(common + "void main() { gl_Position = place(); }",
      "precision mediump float; void main() { gl_FragColor = vec4(0.165, 0.165, 0.165, 1.0); }");
    var ep = new Float32Array(6 * segs.length);
    segs.forEach(function (e, k) { for (var q = 0; q < 6; q++) ep[6 * k + q] = e.v[e.a + q] - C[q % 3]; });
    var fp = new Float32Array(9 * tris.length), fn = new Float32Array(9 * tris.length);
    tris.forEach(function (t, k) {
      [t.a, t.b, t.c].forEach(function (a, j) {
        for (var q = 0; q < 3; q++) { fp[9 * k + 3 * j + q] = t.v[a + q] - C[q]; fn[9 * k + 3 * j + q] = t.n[q]; }
      });
    });
    var faceCount = {};
    tris.forEach(function (t) { faceCount[t.f] = true; });
    faceCount = Object.keys(faceCount).length;
    var pp = new Float32Array(3 * np), pc = new Uint8Array(3 * np);
    for (var i = 0; i < np; i++) {
      var c = pointColor(i);
      for (var q = 0; q < 3; q++) { pp[3 * i + q] = P.xyz[3 * i + q] - C[q]; pc[3 * i + q] = c[q]; }
    }
    function buffer(data) { var b = gl.createBuffer(); gl.bindBuffer(gl.ARRAY_BUFFER, b); gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW); return b; }
    var bufs = { fp: buffer(fp), fn: buffer(fn), pp: buffer(pp), pc: buffer(pc), ep: buffer(ep) };
    function attrib(prog, name, buf, type, norm) {
      var loc = gl.getAttribLocation(prog, name);
      gl.bindBuffer(gl.ARRAY_BUFFER, buf); gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 3, type, norm, 0, 0);
      return loc;
    }
    function uniforms(prog, s, r, u, o) {
      gl.useProgram(prog);
      gl.uniform3fv(gl.getUniformLocation(prog, "r"), r); gl.uniform3fv(gl.getUniformLocation(prog, "u"), u);
      gl.uniform3fv(gl.getUniformLocation(prog, "o"), o);
      gl.uniform2f(gl.getUniformLocation(prog, "halfsize"), W / 2, H / 2);
      gl.uniform2f(gl.getUniformLocation(prog, "pan"), cam.px, cam.py);
      gl.uniform1f(gl.getUniformLocation(prog, "s"), s); gl.uniform1f(gl.getUniformLocation(prog, "depth"), 2 * R);
    }
    return function (s, cx, cy, r, u, o) {
      gl.viewport(0, 0, canvas.width, canvas.height);
      gl.clearColor(1, 1, 1, 1); gl.enable(gl.DEPTH_TEST); gl.depthFunc(gl.LEQUAL);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      uniforms(faces, s, r, u, o);
      gl.uniform3fv(gl.getUniformLocation(faces, "l"), light(r, u, o));
      // Faces pushed back a little in depth, so that their edges draw over them.
      gl.enable(gl.POLYGON_OFFSET_FILL); gl.polygonOffset(1, 1);
      var l1 = attrib(faces, "p", bufs.fp, gl.FLOAT, false), l2 = attrib(faces, "n", bufs.fn, gl.FLOAT, false);
      gl.drawArrays(gl.TRIANGLES, 0, 3 * tris.length);
      gl.disableVertexAttribArray(l1); gl.disableVertexAttribArray(l2);
      gl.disable(gl.POLYGON_OFFSET_FILL);
      if (segs.length) {
        uniforms(lines, s, r, u, o);
        l1 = attrib(lines, "p", bufs.ep, gl.FLOAT, false);
        gl.drawArrays(gl.LINES, 0, 2 * segs.length);
        gl.disableVertexAttribArray(l1);
      }
      // The points over everything (those behind the part were left out by occlusion()).
      gl.clear(gl.DEPTH_BUFFER_BIT);
      uniforms(dots, s, r, u, o);
      gl.uniform1f(gl.getUniformLocation(dots, "size"), 7 * dpr);
      var shown = 0;
      for (var i = 0; i < np; i++) {
        // A hidden point is moved far behind the view volume (clipped).
        var far = hidden[i] ? 1e9 : 0;
        for (var q = 0; q < 3; q++) pp[3 * i + q] = P.xyz[3 * i + q] - C[q] - far * o[q];
        if (!hidden[i]) shown++;
      }
      gl.bindBuffer(gl.ARRAY_BUFFER, bufs.pp); gl.bufferData(gl.ARRAY_BUFFER, pp, gl.DYNAMIC_DRAW);
      l1 = attrib(dots, "p", bufs.pp, gl.FLOAT, false); l2 = attrib(dots, "c", bufs.pc, gl.UNSIGNED_BYTE, true);
      gl.drawArrays(gl.POINTS, 0, np);
      gl.disableVertexAttribArray(l1); gl.disableVertexAttribArray(l2);
      if (gl.getError() !== gl.NO_ERROR) errors.push("WebGL error while drawing");
      return { points: shown, triangles: tris.length, faces: faceCount };
    };
  }
  if (!forced || forced[1] !== "canvas") {
    try {
      var gl = canvas.getContext("webgl", { antialias: false, preserveDrawingBuffer: true });
      if (gl) glr = makeGL(gl);
    } catch (e) {
      glr = null;
      glNote = String(e && e.message || e);
    }
    if (!glr && gl) {
      // A WebGL context that failed to set up keeps its canvas: draw on a fresh one.
      var fresh = canvas.cloneNode(false);
      canvas.parentNode.replaceChild(fresh, canvas);
      canvas = fresh;
    }
  }
  if (!glr) ctx = canvas.getContext("2d");

  function draw() {
    var t0 = performance.now();
    var s = cam.zoom * cam.fit, cx = W / 2 + cam.px, cy = H / 2 + cam.py;
    var r = cam.r, u = cam.u, o = cam.o;
    for (var i = 0; i < np; i++) {
      var x = P.xyz[3 * i] - C[0], y = P.xyz[3 * i + 1] - C[1], z = P.xyz[3 * i + 2] - C[2];
      screen[2 * i] = cx + s * (x * r[0] + y * r[1] + z * r[2]);
      screen[2 * i + 1] = cy - s * (x * u[0] + y * u[1] + z * u[2]);
      depth[i] = x * o[0] + y * o[1] + z * o[2];
    }
    var nh = occlusion(s, cx, cy, r, u, o);
    var n = glr ? glr(s, cx, cy, r, u, o) : draw2d(s, cx, cy, r, u, o);
    var box = canvas.getBoundingClientRect();
    stats = { renderer: glr ? "webgl" : "canvas2d", view: cam.name, points_drawn: n.points, points_hidden: nh, hide_occluded: hideOccluded, outliers_drawn: np - nin, faces_drawn: n.faces, edges_drawn: segs.length, scale: s,
      triangles_drawn: n.triangles, canvas: { left: box.left + window.scrollX, top: box.top + window.scrollY, width: W, height: H },
      render_ms: performance.now() - t0 };
    report();
  }

  // The legend: [min, max] of the data with round ticks and the tolerance band.
  function legend() {
    var lc = document.getElementById("legend"), lw = lc.clientWidth || lc.width, lh = lc.clientHeight || lc.height;
    lc.width = Math.round(lw * dpr); lc.height = Math.round(lh * dpr);
    var g = lc.getContext("2d"), x0 = 40, x1 = lw - 40, lo = D.deviation_min, hi = D.deviation_max;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#fff"; g.fillRect(0, 0, lw, lh);
    var span = hi - lo;
    for (var x = x0; x <= x1; x++) {
      var v = span > 0 ? lo + span * (x - x0) / (x1 - x0) : lo;
      g.fillStyle = css(color(v)); g.fillRect(x, 8, 1, 20);
    }
    g.strokeStyle = "#333"; g.strokeRect(x0, 8, x1 - x0, 20);
    function at(v) { return span > 0 ? x0 + (v - lo) / span * (x1 - x0) : (x0 + x1) / 2; }
    g.fillStyle = "#222"; g.font = "12px sans-serif"; g.textAlign = "center";
    var step = niceStep(span > 0 ? span : 1, 8), ticks = [];
    for (var tv = Math.ceil(lo / step) * step; tv <= hi + step * 1e-9; tv += step) ticks.push(Math.abs(tv) < step * 1e-9 ? 0 : tv);
    var dec = Math.max(0, Math.min(10, -Math.floor(Math.log10(step))));
    ticks.forEach(function (tv) { var x = at(tv); g.fillRect(x, 28, 1, 5); g.fillText(tv.toFixed(dec), x, 46); });
    if (D.tolerance) {
      [-D.tolerance / 2, D.tolerance / 2].forEach(function (b) {
        if (b >= lo && b <= hi) { var x = at(b); g.fillStyle = "#000"; g.fillRect(x - 1, 2, 2, 32); }
      });
      var inside = -D.tolerance / 2 >= lo || D.tolerance / 2 <= hi;
      g.textAlign = "left";
      g.fillText("tolerance band ±" + (D.tolerance / 2) + " (tightest profile tolerance / 2)" + (inside ? ": black marks" : ": beyond the data on both sides"), x0, 62);
    }
    g.textAlign = "right"; g.fillText("signed deviation (" + D.units + ")", x1, 62);
    lc.dataset.min = String(lo); lc.dataset.max = String(hi);
    extra = { legend_min: lo, legend_max: hi, legend_ticks: ticks };
  }
  function niceStep(span, target) {
    var raw = span / target, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
  }

  function report() {
    for (var k in extra) stats[k] = extra[k];
    stats.errors = errors;
    if (glNote) stats.webgl_unavailable = glNote;
    stats.resources = performance.getEntriesByType("resource").length;
    stats.points_total = D.points_total;
    // What the reader sees as text: the title, the face ids of the data and of the table.
    stats.title = document.title;
    stats.data_faces = D.faces;
    stats.table_faces = Array.prototype.map.call(document.querySelectorAll("#faces td:first-child"), function (td) { return td.textContent; });
    document.getElementById("selftest").textContent = JSON.stringify(stats);
  }

  // Interaction.
  var drag = null, pending = false;
  function redraw() { if (!pending) { pending = true; requestAnimationFrame(function () { pending = false; draw(); }); } }
  canvas.addEventListener("contextmenu", function (e) { e.preventDefault(); });
  canvas.addEventListener("mousedown", function (e) { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 }; });
  window.addEventListener("mouseup", function () { drag = null; });
  window.addEventListener("mousemove", function (e) {
    if (drag) {
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) { cam.px += dx; cam.py += dy; } else { turn([0, 0, 1], -dx * 0.01); turn(cam.r, -dy * 0.01); }
      redraw();
      return;
    }
    hover(e);
  });
  canvas.addEventListener("wheel", function (e) { e.preventDefault(); cam.zoom *= Math.exp(-e.deltaY * 0.001); redraw(); }, { passive: false });
  var tip = document.getElementById("tooltip");
  function hover(e) {
    var b = canvas.getBoundingClientRect(), x = e.clientX - b.left, y = e.clientY - b.top, best = -1, bd = 64;
    if (x < 0 || y < 0 || x > W || y > H) { tip.hidden = true; return; }
    for (var i = 0; i < np; i++) {
      if (hidden[i]) continue;
      var d = Math.pow(screen[2 * i] - x, 2) + Math.pow(screen[2 * i + 1] - y, 2);
      if (d < bd) { bd = d; best = i; }
    }
    if (best < 0) { tip.hidden = true; return; }
    tip.textContent = (best < nin ? "" : "outlier (left out of the fit)\n") + "face " + D.faces[P.face[best]] + "\ndeviation " + P.deviation[best].toPrecision(4) + " " + D.units + (best < nin ? "\npoint #" + P.index[best] : "");
    tip.style.left = (x + 12) + "px"; tip.style.top = (y + 12) + "px"; tip.hidden = false;
  }
  var hideBox = document.getElementById("hide-occluded");
  if (hideBox) {
    hideBox.checked = hideOccluded;
    hideBox.addEventListener("change", function () { hideOccluded = hideBox.checked; redraw(); });
  }
  document.querySelectorAll("button[data-view]").forEach(function (b) {
    b.addEventListener("click", function () { preset(b.getAttribute("data-view")); });
  });
  window.addEventListener("beforeprint", function () { document.getElementById("view-print").src = canvas.toDataURL("image/png"); });

  var m = /view=(\w+)/.exec(location.hash);
  preset(m ? m[1] : "iso");
  legend();
  // #hover=K: move the mouse over displayed point K once (what a reader's hover shows, for tests).
  var hv = /hover=(\d+)/.exec(location.hash);
  if (hv && +hv[1] < np) {
    var b0 = canvas.getBoundingClientRect(), k = +hv[1];
    window.dispatchEvent(new MouseEvent("mousemove", { clientX: b0.left + screen[2 * k], clientY: b0.top + screen[2 * k + 1] }));
    extra.tooltip = tip.hidden ? null : tip.textContent;
  }
  report();
})();
