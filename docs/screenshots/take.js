// Takes the SVG screenshots of docs/screenshots/ in Debian's headless chromium (playwright-core
// of tests/integration). Not a test: a person looks at them (docs/service.md, "Formats"). The
// page's screenshots come from its test: `make screenshots`.
//   node docs/screenshots/take.js PLAN.svg OUT.png ...   each SVG alone, at its own size
'use strict';

const fs = require('node:fs');
const path = require('node:path');
const { chromium } = require(path.join(__dirname, '..', '..', 'node_modules',
                                       'playwright-core'));

const here = (name) => path.join(__dirname, name);

async function svgs(browser, pairs) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  for (let i = 0; i + 1 < pairs.length; i += 2) {
    const svg = fs.readFileSync(pairs[i], 'utf8').replace(/^<\?xml[^>]*>/, '');
    await page.setContent(`<body style="margin:0">${svg}</body>`);
    await (await page.$('svg')).screenshot({ path: pairs[i + 1] });
  }
}

(async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium',
                                          args: ['--no-sandbox'] });
  await svgs(browser, process.argv.slice(2));
  await browser.close();
})();
