// The wind compass: a dial whose arrow shows where the wind blows, set by dragging (the point
// pressed is the direction the wind comes FROM, as weather reports give it) or, as a slider,
// by the arrow keys (5 degrees; 1 with Shift). editor.js writes what it reports.
'use strict';

const Compass = (() => {
  const { svg } = Dom;
  const R = 46; // the dial's radius in its 120 x 120 box

  // Compass degrees (clockwise from north) of the point [x, y] of the box about its centre.
  const bearingOf = (x, y) => ((Math.atan2(x - 60, 60 - y) * 180) / Math.PI + 360) % 360;

  // onChange(fromDeg) when the user turns it.
  function create(container, onChange) {
    const dial = svg('svg', { class: 'compass', viewBox: '0 0 120 120', tabindex: '0',
      role: 'slider', 'aria-label': 'Wind direction: where it comes from, degrees from north',
      'aria-valuemin': '0', 'aria-valuemax': '360' });
    dial.append(svg('circle', { cx: 60, cy: 60, r: R, class: 'compass-rim' }));
    for (const [label, x, y] of [['N', 60, 10], ['E', 112, 64], ['S', 60, 118], ['W', 8, 64]])
      dial.append(svg('text', { x, y, 'text-anchor': 'middle' }, label));
    // Drawn pointing north (from the south, blowing north) and turned: the arrow starts at the
    // rim the wind comes from and points downwind.
    const arrow = dial.appendChild(svg('g', { class: 'compass-arrow' }));
    arrow.append(svg('path', { d: `M60,${60 + R - 4}V${60 - R + 14}` }),
                 svg('path', { d: `M52,${60 - R + 16}L60,${60 - R + 4}L68,${60 - R + 16}Z` }));
    container.append(dial);

    let fromDeg = null;
    function show(deg) {
      fromDeg = deg;
      const calm = deg === null;
      dial.classList.toggle('calm', calm);
      // From the north means blowing south: the north-pointing arrow turned by from + 180.
      arrow.setAttribute('transform', `rotate(${calm ? 180 : (deg + 180) % 360} 60 60)`);
      dial.setAttribute('aria-valuenow', calm ? '0' : String(Math.round(deg)));
      dial.setAttribute('aria-valuetext', calm ? 'no wind' : `from ${Math.round(deg)} degrees`);
    }

    const fromEvent = (e) => {
      const r = dial.getBoundingClientRect();
      const x = ((e.clientX - r.left) / r.width) * 120;
      const y = ((e.clientY - r.top) / r.height) * 120;
      onChange(Math.round(bearingOf(x, y)));
    };
    let dragging = false;
    dial.addEventListener('pointerdown', (e) => {
      dragging = true;
      dial.setPointerCapture(e.pointerId);
      fromEvent(e);
    });
    dial.addEventListener('pointermove', (e) => dragging && fromEvent(e));
    dial.addEventListener('pointerup', () => { dragging = false; });
    dial.addEventListener('keydown', (e) => {
      const step = e.shiftKey ? 1 : 5;
      const turn = { ArrowRight: step, ArrowUp: step, ArrowLeft: -step, ArrowDown: -step }[e.key];
      if (turn === undefined) return;
      e.preventDefault();
      onChange(((fromDeg ?? 0) + turn + 360) % 360);
    });
    show(null);
    return { show };
  }

  return { create };
})();
