// The page's one element helper: html(tag, attrs, ...children) and svg(tag, attrs, ...children)
// make an element (SVG's in its namespace), set each attribute with setAttribute (so `class`
// and SVG's hyphenated names work alike) and append the children: nodes, or strings as text;
// null and undefined are skipped, so that an optional child can be written inline.
'use strict';

const Dom = (() => {
  const SVG = 'http://www.w3.org/2000/svg';

  function filled(e, attrs, children) {
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    for (const c of children) if (c !== null && c !== undefined) e.append(c);
    return e;
  }

  const html = (tag, attrs = {}, ...children) =>
    filled(document.createElement(tag), attrs, children);
  const svg = (tag, attrs = {}, ...children) =>
    filled(document.createElementNS(SVG, tag), attrs, children);

  return { html, svg };
})();
