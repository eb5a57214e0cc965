// The map's geography: lon/lat <-> the scenario's local frame (x east, y north, metres about
// its `origin`), the coastlines of /ui/world.json cut to the region about an origin, and the
// graticule's lines. No drawing here (map.js draws).
'use strict';

const MapGeo = (() => {
  // WGS84, as GeographicLib's LocalCartesian, which api/geo.cpp uses.
  const A = 6378137;
  const F = 1 / 298.257223563;
  const E2 = F * (2 - F);
  const RAD = Math.PI / 180;
  // The coastlines are kept within this many degrees of latitude of the origin (and the same
  // ground distance in longitude): ~550 km, beyond any mission's few km. Within it the tangent
  // plane stays one-to-one and within |q|^2 / 2R (24 km at the edge, 0.8 m at 100 km) of the
  // ellipsoid, which a map of the mission's region cannot show; beyond it, points behind the
  // horizon would fold back onto the plane.
  const REGION_DEG = 5;

  function ecef(latDeg, lonDeg, h) {
    const lat = latDeg * RAD;
    const lon = lonDeg * RAD;
    const n = A / Math.sqrt(1 - E2 * Math.sin(lat) ** 2);
    return [(n + h) * Math.cos(lat) * Math.cos(lon), (n + h) * Math.cos(lat) * Math.sin(lon),
            (n * (1 - E2) + h) * Math.sin(lat)];
  }

  function geodetic([X, Y, Z]) {
    const p = Math.hypot(X, Y);
    let lat = Math.atan2(Z, p * (1 - E2));
    let h = 0;
    for (let i = 0; i < 6; ++i) {
      const n = A / Math.sqrt(1 - E2 * Math.sin(lat) ** 2);
      h = p / Math.cos(lat) - n;
      lat = Math.atan2(Z, p * (1 - E2 * n / (n + h)));
    }
    return { lat: lat / RAD, lon: Math.atan2(Y, X) / RAD, h };
  }

  // The local frame at origin {lat, lon}: the same map as api/geo.cpp's GeoFrame (earth-centred
  // coordinates turned into east-north-up at the origin, height 0), so that a buoy given as
  // {lat, lon} lies where the server puts it, to rounding.
  function frame(origin) {
    const o = ecef(origin.lat, origin.lon, 0);
    const sinLat = Math.sin(origin.lat * RAD);
    const cosLat = Math.cos(origin.lat * RAD);
    const sinLon = Math.sin(origin.lon * RAD);
    const cosLon = Math.cos(origin.lon * RAD);
    const east = [-sinLon, cosLon, 0];
    const north = [-sinLat * cosLon, -sinLat * sinLon, cosLat];
    const up = [cosLat * cosLon, cosLat * sinLon, sinLat];
    const dot = (u, v) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    const toLocal = (lon, lat) => {
      const p = ecef(lat, lon, 0);
      const d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
      return [dot(d, east), dot(d, north)];
    };
    // Its inverse onto the ellipsoid (not the plane's point, which lies above it): the height
    // below the plane found by a fixed point, as GeoFrame::to_geo does.
    const toGeo = ([x, y]) => {
      let u = 0;
      let g = null;
      for (let i = 0; i < 4; ++i) {
        g = geodetic([0, 1, 2].map((k) => o[k] + x * east[k] + y * north[k] + u * up[k]));
        u -= g.h;
      }
      return { lat: g.lat, lon: g.lon };
    };
    return { origin, toLocal, toGeo };
  }

  // The lon/lat box of the region kept about the origin.
  function region(origin) {
    const dLon = Math.min(180, REGION_DEG / Math.max(0.05, Math.cos(origin.lat * RAD)));
    return { west: origin.lon - dLon, east: origin.lon + dLon,
             south: Math.max(-90, origin.lat - REGION_DEG),
             north: Math.min(90, origin.lat + REGION_DEG) };
  }

  // Sutherland-Hodgman: the ring cut to the box, one side at a time (the box is convex, so the
  // result is one ring, its cut edges along the box's sides).
  function clipRing(ring, box) {
    const sides = [[(p) => p[0] >= box.west, (p, q) => cutAt(p, q, 0, box.west)],
                   [(p) => p[0] <= box.east, (p, q) => cutAt(p, q, 0, box.east)],
                   [(p) => p[1] >= box.south, (p, q) => cutAt(p, q, 1, box.south)],
                   [(p) => p[1] <= box.north, (p, q) => cutAt(p, q, 1, box.north)]];
    let points = ring;
    for (const [inside, cut] of sides) {
      const out = [];
      for (let i = 0; i < points.length; ++i) {
        const p = points[i];
        const q = points[(i + 1) % points.length];
        if (inside(p)) out.push(p);
        if (inside(p) !== inside(q)) out.push(cut(p, q));
      }
      points = out;
      if (points.length === 0) break;
    }
    return points;
  }

  function cutAt(p, q, axis, value) {
    const t = (value - p[axis]) / (q[axis] - p[axis]);
    return [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
  }

  // /ui/world.json (web/world/build_world.js): each ring [lon0, lat0, dlon, dlat, ...] in
  // integer units; decoded to rings of [lon, lat] degrees, each with its box.
  function decodeWorld(asset) {
    const units = asset.units_per_degree;
    return asset.rings.map((flat) => {
      const ring = [];
      let lon = 0;
      let lat = 0;
      for (let i = 0; i < flat.length; i += 2) {
        lon += flat[i];
        lat += flat[i + 1];
        ring.push([lon / units, lat / units]);
      }
      const lons = ring.map((p) => p[0]);
      const lats = ring.map((p) => p[1]);
      return { ring, west: Math.min(...lons), east: Math.max(...lons),
               south: Math.min(...lats), north: Math.max(...lats) };
    });
  }

  let world = null;
  const loadWorld = () => {
    world = world || fetch('/ui/world.json').then((r) => {
      if (!r.ok) throw new Error(`/ui/world.json: ${r.status}`);
      return r.json();
    }).then(decodeWorld);
    return world;
  };

  // The land about the frame's origin: rings of [x, y] metres.
  function landNear(rings, f) {
    const box = region(f.origin);
    const near = rings.filter((r) => r.east >= box.west && r.west <= box.east &&
                                     r.north >= box.south && r.south <= box.north);
    return near.map((r) => clipRing(r.ring, box))
      .filter((ring) => ring.length >= 3)
      .map((ring) => ring.map(([lon, lat]) => f.toLocal(lon, lat)));
  }

  // A step of 1, 2 or 5 times a power of ten, the first at least `least`.
  function niceStep(least) {
    const power = 10 ** Math.floor(Math.log10(least));
    return [1, 2, 5, 10].map((m) => m * power).find((s) => s >= least * (1 - 1e-9));
  }

  // Meridians and parallels over the box {west, east, south, north} (degrees), about `lines`
  // of each: [{kind: 'meridian'|'parallel', value, points: [[lon, lat], ...]}].
  function graticule(box, lines = 5) {
    const step = niceStep(Math.max(box.east - box.west, box.north - box.south) / lines);
    const out = [];
    const samples = 16;
    const along = (from, to) =>
      Array.from({ length: samples + 1 }, (_, i) => from + (to - from) * (i / samples));
    // Counted in steps, not summed: 10.1 + 0.1 + ... drifts off the round values.
    const values = (from, to) => {
      const first = Math.ceil(from / step);
      return Array.from({ length: Math.max(0, Math.floor(to / step) - first + 1) },
                        (_, i) => Number(((first + i) * step).toFixed(6)));
    };
    for (const lon of values(box.west, box.east))
      out.push({ kind: 'meridian', value: lon, step,
                 points: along(box.south, box.north).map((lat) => [lon, lat]) });
    for (const lat of values(box.south, box.north))
      out.push({ kind: 'parallel', value: lat, step,
                 points: along(box.west, box.east).map((lon) => [lon, lat]) });
    return out;
  }

  return { frame, region, loadWorld, landNear, graticule, niceStep };
})();
