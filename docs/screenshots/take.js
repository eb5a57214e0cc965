// Takes the screenshots of docs/screenshots/ in Debian's headless chromium (playwright-core of
// tests/integration). Not a test: a person looks at them (docs/service.md, "The dispatcher page").
//   node docs/screenshots/take.js svg PLAN.svg OUT.png ...   each SVG alone, at its own size
//   node docs/screenshots/take.js page http://127.0.0.1:8080 EXAMPLE.json
//        the page with a validation error, then with EXAMPLE's plan, and /docs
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

async function pages(browser, base, example) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${base}/`);
  await page.waitForSelector('body[data-ready=true]');
  await page.fill('#scenario', JSON.stringify({
    buoys: [{ id: 'b1', position: [0, 0], data_bits: -5 }],
    wind: { speed: -3, from_deg: 0 },
    mission: { type: 'transit', start: [-600, 0] },
  }, null, 2));
  await page.click('#submit');
  await page.waitForSelector('.field-error');
  await page.screenshot({ path: here('page-validation.png') });
  await page.selectOption('#example', example);
  await page.waitForFunction(() => document.getElementById('scenario').value.includes('buoys'));
  await page.click('#submit');
  await page.waitForSelector('#plan-svg svg', { timeout: 300000 });
  await page.screenshot({ path: here('page-plan.png'), fullPage: true });
  await page.goto(`${base}/docs`, { waitUntil: 'networkidle' });
  await page.screenshot({ path: here('docs.png') });
}

(async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium',
                                          args: ['--no-sandbox'] });
  const [mode, ...rest] = process.argv.slice(2);
  if (mode === 'svg') await svgs(browser, rest);
  else await pages(browser, rest[0], rest[1]);
  await browser.close();
})();
