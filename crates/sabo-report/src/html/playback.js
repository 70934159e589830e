// The playback of results.html: draws the frames of the JSON block
// #playback-data on the canvas, with play/pause and a time slider. Plain
// JavaScript, nothing loaded. Without scripts the page shows #final (the
// final state as SVG); this script swaps it for the canvas. The URL's hash
// picks the first frame shown: #t=SECONDS (the last frame at or before) or
// #frame=K; default the last frame (the final state). The body's
// data-playback ("drawn"), data-frame, data-checksum (of the canvas'
// pixels) and data-canvas (its rectangle in the page, CSS px) say what was
// drawn and where, for the page's tests.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('playback-data').textContent);
  var player = document.getElementById('player');
  var canvas = document.getElementById('playback-canvas');
  var slider = document.getElementById('playback-slider');
  var button = document.getElementById('playback-play');
  var label = document.getElementById('playback-time');
  var chains = document.getElementById('playback-chains');
  var ctx = canvas.getContext('2d');
  var b = data.bounds, W = b[2] - b[0], H = b[3] - b[1];
  var frames = data.frames, axes = data.axes, au = data.angle_unit;
  var current = frames.length - 1, timer = null;

  function size() {
    var css = Math.min(player.clientWidth || 900, 1100);
    var h = css * H / W;
    if (h > 720) { h = 720; css = h * W / H; }
    var r = window.devicePixelRatio || 1;
    canvas.style.width = Math.round(css) + 'px';
    canvas.style.height = Math.round(h) + 'px';
    canvas.width = Math.max(1, Math.round(css * r));
    canvas.height = Math.max(1, Math.round(h * r));
  }

  function checksum() {
    var px = ctx.getImageData(0, 0, canvas.width, canvas.height).data, sum = 0;
    for (var k = 0; k < px.length; k += 4 * 7) {
      sum = (sum * 31 + px[k] + 3 * px[k + 1] + 7 * px[k + 2]) % 1000000007;
    }
    return sum;
  }

  function draw(k) {
    current = k;
    var f = frames[k], r = window.devicePixelRatio || 1, s = canvas.width / W;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.setTransform(s, 0, 0, -s, -b[0] * s, b[3] * s);
    ctx.beginPath();
    for (var i = 0, n = axes.length / 2; i < n; i++) {
      var x = f.p[3 * i], y = f.p[3 * i + 1], a = f.p[3 * i + 2] * au;
      ctx.moveTo(x + axes[2 * i] * Math.cos(a), y + axes[2 * i] * Math.sin(a));
      ctx.ellipse(x, y, axes[2 * i], axes[2 * i + 1], a, 0, 2 * Math.PI);
    }
    ctx.fillStyle = '#d9cdb0';
    ctx.fill();
    ctx.lineWidth = r / s;
    ctx.strokeStyle = '#6b5a3a';
    ctx.stroke();
    if (chains.checked) {
      ctx.strokeStyle = '#c0392b';
      ctx.lineCap = 'round';
      for (var c = 0; c < f.c.length; c += 3) {
        var p = f.c[c], q = f.c[c + 1];
        ctx.lineWidth = Math.max(0.5, 6 * f.c[c + 2] / 100) * r / s;
        ctx.beginPath();
        ctx.moveTo(f.p[3 * p], f.p[3 * p + 1]);
        ctx.lineTo(f.p[3 * q], f.p[3 * q + 1]);
        ctx.stroke();
      }
    }
    ctx.strokeStyle = '#222';
    ctx.lineCap = 'round';
    ctx.lineWidth = 3 * r / s;
    data.walls.forEach(function (w) {
      ctx.setLineDash(w[4] ? [8 * r / s, 8 * r / s] : []);
      ctx.beginPath();
      ctx.moveTo(w[0], w[1]);
      ctx.lineTo(w[2], w[3]);
      ctx.stroke();
    });
    ctx.setLineDash([]);
    slider.value = String(k);
    label.textContent = 't = ' + f.t.toFixed(3) + ' s (frame ' + (k + 1) + ' of ' + frames.length +
      (f.fmax > 0 ? '; largest contact force ' + f.fmax.toPrecision(3) + ' N' : '') + ')';
    var rc = canvas.getBoundingClientRect();
    document.body.setAttribute('data-canvas', [rc.left + window.scrollX, rc.top + window.scrollY, rc.width,
      rc.height].map(Math.round).join(','));
    document.body.setAttribute('data-frame', String(k));
    document.body.setAttribute('data-checksum', String(checksum()));
    document.body.setAttribute('data-playback', 'drawn');
  }

  function stop() {
    if (timer !== null) { clearInterval(timer); timer = null; }
    button.textContent = 'Play';
  }

  function play() {
    if (timer !== null) { stop(); return; }
    if (current >= frames.length - 1) { draw(0); }
    button.textContent = 'Pause';
    timer = setInterval(function () {
      if (current >= frames.length - 1) { stop(); return; }
      draw(current + 1);
    }, Math.max(40, Math.min(250, 6000 / frames.length)));
  }

  function fromHash() {
    var m = /^#t=([0-9.eE+-]+)$/.exec(location.hash), k = frames.length - 1;
    if (m) {
      var t = parseFloat(m[1]);
      for (k = 0; k + 1 < frames.length && frames[k + 1].t <= t; k++) { /* the last at or before t */ }
    } else if ((m = /^#frame=([0-9]+)$/.exec(location.hash))) {
      k = Math.min(frames.length - 1, parseInt(m[1], 10));
    }
    return k;
  }

  document.getElementById('final').hidden = true;
  player.hidden = false;
  slider.max = String(frames.length - 1);
  slider.addEventListener('input', function () { stop(); draw(parseInt(slider.value, 10)); });
  button.addEventListener('click', play);
  chains.addEventListener('change', function () { draw(current); });
  window.addEventListener('resize', function () { size(); draw(current); });
  window.addEventListener('hashchange', function () { stop(); draw(fromHash()); });
  size();
  draw(fromHash());
})();
