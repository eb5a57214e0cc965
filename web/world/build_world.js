// Generates web/world.json, the map's coastlines, from Natural Earth's land polygons (public
// domain) as the npm package world-atlas ships them (TopoJSON). Run ahead of time by
// `make world-asset` and committed: the page and the build never fetch anything. A ctest
// (web_world_current) runs this again and fails when the committed asset differs.
//
// Usage: node web/world/build_world.js [output]   (default: web/world.json)
'use strict';

const fs = require('fs');
const path = require('path');

const SOURCE = 'world-atlas/land-50m.json';
// Degrees are stored as integers of 1/UNITS degree: 1e-3 degree is at most 111 m, finer than
// the 1:50m data itself. Each ring is flat, [lon0, lat0, dlon1, dlat1, ...]: its first point
// and then each point's step from the previous one, which halves the asset (0.46 MB, not 1 MB
// as [lon, lat] pairs with 3 decimals). web/map_world.js decodes it.
const UNITS = 1000;

// TopoJSON arcs: quantized, each point a delta from the previous one; the transform scales
// the integers back to degrees (https://github.com/topojson/topojson-specification).
function decodeArcs(topology) {
  const { scale, translate } = topology.transform;
  return topology.arcs.map((arc) => {
    let x = 0;
    let y = 0;
    return arc.map(([dx, dy]) => {
      x += dx;
      y += dy;
      return [x * scale[0] + translate[0], y * scale[1] + translate[1]];
    });
  });
}

// A ring is a list of arc indices; ~i is arc i reversed. Consecutive arcs share their joint.
function ringPoints(arcIndices, arcs) {
  const points = [];
  for (const index of arcIndices) {
    const arc = index >= 0 ? arcs[index] : arcs[~index].slice().reverse();
    points.push(...(points.length ? arc.slice(1) : arc));
  }
  return points;
}

// The ring in integer units, delta-encoded, consecutive repeats dropped; null when too few
// points are left to enclose land.
function compactRing(points) {
  const out = [];
  let lastLon = 0;
  let lastLat = 0;
  for (const [lon, lat] of points) {
    const x = Math.round(lon * UNITS);
    const y = Math.round(lat * UNITS);
    if (out.length && x === lastLon && y === lastLat) continue;
    out.push(x - lastLon, y - lastLat);
    lastLon = x;
    lastLat = y;
  }
  return out.length >= 8 ? out : null;
}

function landRings(topology) {
  const arcs = decodeArcs(topology);
  const rings = [];
  for (const geometry of topology.objects.land.geometries) {
    const polygons = geometry.type === 'Polygon' ? [geometry.arcs] : geometry.arcs;
    for (const polygon of polygons)
      for (const ring of polygon) {
        const points = compactRing(ringPoints(ring, arcs));
        if (points) rings.push(points);
      }
  }
  return rings;
}

function main() {
  const output = process.argv[2] || path.join(__dirname, '..', 'world.json');
  const topology = JSON.parse(fs.readFileSync(require.resolve(SOURCE), 'utf8'));
  const version = require('world-atlas/package.json').version;
  const rings = landRings(topology);
  const source = `Natural Earth 1:50m land (public domain), from world-atlas ${version}, ` +
    'by web/world/build_world.js';
  // One ring a line: a regenerated asset's diff stays readable.
  const lines = rings.map((r) => JSON.stringify(r));
  const text = `{"source":${JSON.stringify(source)},"units_per_degree":${UNITS},` +
    `"encoding":"each ring: lon0, lat0, then each point's step from the previous",\n` +
    `"rings":[\n${lines.join(',\n')}\n]}\n`;
  fs.writeFileSync(output, text);
  const points = rings.reduce((n, r) => n + r.length / 2, 0);
  console.log(`${output}: ${rings.length} rings, ${points} points, ${text.length} bytes`);
}

main();
