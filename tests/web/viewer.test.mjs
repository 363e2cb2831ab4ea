// End-to-end tests of the browser viewer (web/) in headless Chromium against the real
// svr-server (CPU backend): node --test tests/web/viewer.test.mjs (see tests/web/README.md).
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { cpSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as h from './harness.mjs';
import { ORIENTED, MIRRORED, LABELS, labelNames } from './volumes.mjs';

const chromium = await h.loadPlaywright(); // fails, never skips, when something is missing

const T = { timeout: 60000 };
const TOKEN = 's3cret';

describe('svr viewer in headless Chromium', () => {
    let data, server, browser;

    before(async () => {
        data = await h.makeData();
        server = await h.Server.start({ data: data.data });
        browser = await h.launchBrowser(chromium);
    });

    after(async () => {
        await browser?.close().catch(() => {});
        await server?.stop();
        data?.remove();
    });

    // A fresh context on `dataset` (the page's default when null); closed whatever happens.
    async function withViewer(dataset, fn, srv = server) {
        const { context, page } = dataset ? await h.openDataset(browser, srv, dataset) : await h.newPage(browser, srv.url, { server: srv });
        try {
            return await h.withContext(page, srv, () => fn(page, context));
        } finally {
            await context.close();
        }
    }

    const text = (page, sel) => page.locator(sel).innerText({ timeout: 5000 });

    // `promise`, or a failure saying `what` after `ms`; the timer does not outlive it.
    async function within(promise, ms, what) {
        let timer;
        try {
            return await Promise.race([promise, new Promise((_, reject) => { timer = setTimeout(() => reject(new Error(`${what} within ${ms} ms`)), ms); })]);
        } finally {
            clearTimeout(timer);
        }
    }

    test('the first frame appears: a final frame, not uniform, FINAL in the status, the volume dims', T, async () => {
        await withViewer(null, async (page) => {
            const a = await h.viewAttrs(page);
            assert.ok(Number(a.frames) >= 1, `data-frames ${a.frames}`);
            assert.equal(a.final, 'true');
            assert.equal(a.kind, 'final');
            assert.ok(Number(a.width) > 0 && Number(a.height) > 0, `frame size ${a.width}x${a.height}`);
            const sig = await h.viewSignature(page);
            assert.ok(sig.std > 4, `the canvas is (nearly) uniform: luminance std ${sig.std.toFixed(2)}, mean ${sig.mean.toFixed(1)}`);
            await h.waitForState(page, 'final');
            assert.match(await text(page, '#status'), /FINAL/);
            const name = await page.inputValue('#dataset');
            const { dims } = await server.api(`/api/v1/datasets/${name}`);
            const volume = await text(page, '#status-volume');
            assert.match(volume, new RegExp(dims.join('\\D+')), `#status-volume "${volume}" does not show ${dims.join('x')} (${name})`);
        });
    });

    test('a left drag gives interactive frames, then a final frame; the status goes interactive -> final', T, async () => {
        await withViewer('ct', async (page) => {
            const before = await h.viewSignature(page);
            const n0 = await h.frameCount(page);
            const [f0, s0] = await page.evaluate(() => [window.__svrTest.frames.length, window.__svrTest.states.length]);
            await h.drag(page, { from: [0.25, 0.5], to: [0.5, 0.42], steps: 25, stepMs: 40 });
            const tUp = await page.evaluate(() => performance.now());
            await h.waitForFinal(page, n0, { what: 'after a left drag on #view' });
            await h.waitForState(page, 'final');
            const { frames, states } = await page.evaluate(([f0, s0]) => ({
                frames: window.__svrTest.frames.slice(f0), states: window.__svrTest.states.slice(s0),
            }), [f0, s0]);
            const during = frames.filter((f) => f.t <= tUp).map((f) => f.kind);
            const kinds = frames.map((f) => f.kind).join(' ');
            assert.ok(during.includes('interactive'), `no interactive frame while dragging: ${kinds}`);
            assert.equal(frames[frames.length - 1].kind, 'final', `the last frame after the drag: ${kinds}`);
            assert.equal(frames[frames.length - 1].final, 'true');
            const st = states.map((s) => s.state);
            assert.ok(st.includes('interactive'), `#status never said interactive: ${st.join(' > ')}`);
            assert.ok(st.indexOf('interactive') < st.lastIndexOf('final'), `#status did not go interactive -> final: ${st.join(' > ')}`);
            assert.match(await text(page, '#status'), /FINAL/);
            const d = h.difference(before, await h.viewSignature(page));
            assert.ok(h.differs(d), `the final frame after the drag looks like the one before (${h.fmtDiff(d)})`);
        });
    });

    test('a #tf-editor curve-point drag and a #tf-preset change each change the picture', T, async () => {
        await withViewer('ct', async (page) => {
            await h.need(page, '#tf-preset', '#tf-editor');
            const presets = await page.$$eval('#tf-preset option', (os) => os.map((o) => o.value));
            for (const p of ['ct-bone', 'ct-soft-tissue', 'ct-spike'])
                assert.ok(presets.includes(p), `#tf-preset lacks ${p}: ${presets.join(', ')}`);
            if ((await page.inputValue('#tf-preset')) !== 'ct-bone') await h.selectAndSettle(page, '#tf-preset', 'ct-bone');
            const sig0 = await h.viewSignature(page);

            // ct-bone's most opaque interior point (1000 HU, the phantom's skull is 1216 HU),
            // dragged to the bottom (transparent): the skull turns translucent.
            const editor = page.locator('#tf-editor');
            const pointsAttr = await editor.getAttribute('data-points');
            const points = JSON.parse(pointsAttr || '[]');
            assert.ok(points.length >= 3, `#tf-editor data-points: ${pointsAttr}`);
            await editor.scrollIntoViewIfNeeded(); // the drag is in page coordinates
            const box = await editor.boundingBox();
            const [px, py] = points.slice(1, -1).reduce((best, p) => (p[1] < best[1] ? p : best));
            const ty = box.height - 2;
            const n0 = await h.frameCount(page);
            await page.mouse.move(box.x + px, box.y + py);
            await page.mouse.down();
            for (let i = 1; i <= 10; ++i) {
                await page.mouse.move(box.x + px, box.y + py + ((ty - py) * i) / 10);
                await page.waitForTimeout(30);
            }
            await page.mouse.up();
            await h.waitForFinal(page, n0, { what: `after dragging the #tf-editor point at (${px}, ${py}) to y ${ty}` });
            const moved = await editor.getAttribute('data-points');
            assert.notEqual(moved, pointsAttr, `dragging the point at (${px}, ${py}) moved nothing: ${moved}`);
            const sig1 = await h.viewSignature(page);
            const d1 = h.difference(sig0, sig1);
            assert.ok(h.differs(d1), `the curve-point drag did not change the picture (${h.fmtDiff(d1)})`);

            await h.selectAndSettle(page, '#tf-preset', 'ct-soft-tissue');
            const d2 = h.difference(sig1, await h.viewSignature(page));
            assert.ok(h.differs(d2), `preset ct-soft-tissue: the picture did not change (${h.fmtDiff(d2)})`);
        });
    });

    test('the #method selector changes the method of the next final frame and the picture', T, async () => {
        await withViewer('ct', async (page) => {
            await h.need(page, '#method');
            const first = await page.inputValue('#method');
            assert.equal((await h.viewAttrs(page)).method, first, 'data-method of the first frame vs #method');
            let prev = await h.viewSignature(page);
            // Every method once. The picture must change on each step between split and linear;
            // nearest and linear differ little at level 0, and at the final frame's level 0 split
            // is nearest's voxels lit by the same gradients (store/uniform_normals.h), so those two
            // differ only at brick borders.
            const steps = { split: ['linear', 'split', 'nearest'], nearest: ['split', 'linear', 'split'],
                            linear: ['split', 'nearest'] }[first];
            assert.ok(steps, `#method shows "${first}"`);
            let previous = first;
            for (const method of steps) {
                const a = await h.selectAndSettle(page, '#method', method);
                assert.equal(a.method, method, `data-method of the final frame after choosing ${method}`);
                const sig = await h.viewSignature(page);
                const d = h.difference(prev, sig);
                if ((method === 'linear' && previous === 'split') || (method === 'split' && previous === 'linear'))
                    assert.ok(h.differs(d), `method ${method}: the picture did not change (${h.fmtDiff(d)})`);
                prev = sig;
                previous = method;
            }
        });
    });

    test('the #blend selector switches to maximum intensity projection and back, and the link records it', T, async () => {
        await withViewer('ct', async (page) => {
            await h.need(page, '#blend');
            assert.equal(await page.inputValue('#blend'), 'composite', 'the blend mode a viewer opens with');
            const composite = await h.viewSignature(page);
            await h.selectAndSettle(page, '#blend', 'maximum');
            const maximum = await h.viewSignature(page);
            const d = h.difference(composite, maximum);
            assert.ok(h.differs(d), `maximum intensity: the picture did not change (${h.fmtDiff(d)})`);
            await page.waitForFunction(() => location.hash.includes('blend=maximum'), null, { timeout: 5000 });
            await h.selectAndSettle(page, '#blend', 'composite');
            const back = h.difference(maximum, await h.viewSignature(page));
            assert.ok(h.differs(back), `back to composite: the picture did not change (${h.fmtDiff(back)})`);
        });
    });

    test('#preintegration takes edits only under linear, changes the picture of a thin band, and the link keeps it', T, async () => {
        // A band of opacity 1/62 of the way between the CT phantom's air (the range's minimum)
        // and its body (992 HU above): crossed at every skin boundary, a plateau nowhere, and
        // thinner than the values one step passes, so point samples catch it at scattered pixels
        // and pre-integration at every one.
        const { valueRange: r } = await server.api('/api/v1/datasets/ct');
        const c = r.min + 496, w = 16;
        const tf = { kind: 'scalar', opacities: [r.min, 0, c - w, 0, c, 1, c + w, 0, r.max, 0] };
        const url = `${server.url}#dataset=ct&method=split&tf=${encodeURIComponent(JSON.stringify(tf))}`;
        const { context, page } = await h.newPage(browser, url, { server });
        try {
            await h.withContext(page, server, async () => {
                await h.need(page, '#preintegration', '#method');
                assert.equal(await page.isChecked('#preintegration'), false, 'pre-integration is off when a view opens');
                assert.equal(await page.isDisabled('#preintegration'), true, 'the checkbox takes edits under split, where pre-integration does not apply');
                await h.selectAndSettle(page, '#method', 'linear');
                assert.equal(await page.isDisabled('#preintegration'), false, 'the checkbox is still disabled under linear');
                const sampled = await h.viewSignature(page);
                const n = await h.frameCount(page);
                await page.check('#preintegration');
                const a = await h.waitForFinal(page, n, { what: 'after checking #preintegration' });
                assert.equal(a.method, 'linear');
                const integrated = await h.viewSignature(page);
                const d = h.difference(sampled, integrated);
                assert.ok(h.differs(d), `pre-integration did not change the thin band's picture (${h.fmtDiff(d)})`);
                await page.waitForFunction(() => location.hash.includes('preintegration=1'), null, { timeout: 5000 });
                await roundTrip(page, 'linear + pre-integration');
            });
        } finally {
            await context.close();
        }
    });

    for (const [name, volume] of [['oriented', ORIENTED], ['mirrored', MIRRORED]])
    test(`the anatomical view buttons A P L R S I put the ${name} phantom's blobs on the expected sides`, T, async () => {
        const desc = await server.api(`/api/v1/datasets/${name}`);
        assert.deepEqual(desc.directions, volume.directions, `directions of the ${name} NRRD`);
        assert.deepEqual(desc.dims, volume.dims);
        assert.deepEqual(desc.spacing, volume.spacing);
        // B: the bright blob (patient left, superior); M: the medium one (anterior). Signs of
        // B - M in the image (x to the right, y up) under the conventions of the views.
        const expected = {
            A: [+1, +1], // from the front: patient's left on the image's right, superior up
            P: [-1, +1], // from behind: left on the left
            L: [+1, +1], // from the left: anterior (M) on the image's left, superior up
            R: [-1, +1], // from the right: anterior on the right
            S: [-1, -1], // from above, anterior up: left on the left, M above B
            I: [+1, -1], // from below, anterior up: left on the right
        };
        await withViewer(name, async (page) => {
            await h.need(page, ...Object.keys(expected).map((v) => `#view-${v}`));
            const problems = [], seen = [];
            let firstClick = true;
            for (const [view, [sx, sy]] of Object.entries(expected)) {
                const n = await h.frameCount(page);
                await page.click(`#view-${view}`);
                await h.waitForFinal(page, n, { allowSame: firstClick, what: `after #view-${view}` });
                firstClick = false;
                const { width, height, blobs } = await h.blobs(page, { threshold: 20 });
                if (blobs.length < 2) {
                    problems.push(`${view}: ${blobs.length} blob(s) in the picture, 2 expected: ${JSON.stringify(blobs)}`);
                    continue;
                }
                const [B, M] = blobs.slice(0, 2).sort((a, b) => b.mean - a.mean);
                const dx = B.x - M.x, dy = M.y - B.y, min = 0.03 * Math.min(width, height);
                seen.push(`${view}: B (${B.x.toFixed(0)}, ${B.y.toFixed(0)}) M (${M.x.toFixed(0)}, ${M.y.toFixed(0)})`);
                if (Math.sign(dx) !== sx || Math.abs(dx) < min)
                    problems.push(`${view}: bright blob ${dx > 0 ? 'right' : 'left'} of the anterior one by ${dx.toFixed(0)} px, expected ${sx > 0 ? 'right' : 'left'}`);
                if (Math.sign(dy) !== sy || Math.abs(dy) < min)
                    problems.push(`${view}: bright blob ${dy > 0 ? 'above' : 'below'} the anterior one by ${dy.toFixed(0)} px, expected ${sy > 0 ? 'above' : 'below'}`);
            }
            assert.deepEqual(problems, [], `centroids: ${seen.join('; ')}`);
        });
    });

    // The axes' names in the panel: where each index axis runs in the patient (volumes.mjs).
    const clipNames = { oriented: ['L → R', 'I → S', 'A → P'], mirrored: ['R → L', 'I → S', 'A → P'] };
    for (const [name, volume] of [['oriented', ORIENTED], ['mirrored', MIRRORED]])
    test(`the #clip box names the ${name} phantom's axes by patient direction, cuts its left half away (the bright blob), the link keeps it, Reset restores both blobs`, T, async () => {
        await withViewer(name, async (page) => {
            await h.need(page, '#view-A', '#clip-enabled', '#clip-reset', '#clip-name-0', '#clip-min-0', '#clip-max-0');
            let n = await h.frameCount(page);
            await page.click('#view-A');
            await h.waitForFinal(page, n, { allowSame: true, what: 'after #view-A' });
            const whole = await h.blobs(page, { threshold: 20 });
            assert.equal(whole.blobs.length, 2, `blobs before clipping: ${JSON.stringify(whole.blobs)}`);
            // The axis that runs between the patient's right and left, as the panel names it.
            const names = await page.$$eval('[id^=clip-name-]', (els) => els.map((e) => e.textContent));
            assert.deepEqual(names, clipNames[name], 'the clip box\'s axis names');
            const axis = names.findIndex((t) => /^(L → R|R → L)$/.test(t));
            const towardsRight = names[axis] === 'L → R'; // then the left half is the low half
            n = await h.frameCount(page);
            await page.$eval(towardsRight ? `#clip-min-${axis}` : `#clip-max-${axis}`, (el) => {
                el.value = String(Number(el.max) / 2);
                el.dispatchEvent(new Event('input', { bubbles: true }));
                el.dispatchEvent(new Event('change', { bubbles: true }));
            });
            await h.waitForFinal(page, n, { what: 'after moving a clip face' });
            assert.equal(await page.isChecked('#clip-enabled'), true, 'moving a face turns the box on');
            const clipped = await h.blobs(page, { threshold: 20 });
            assert.equal(clipped.blobs.length, 1, `blobs with the left half clipped: ${JSON.stringify(clipped.blobs)}`);
            const [M] = clipped.blobs;
            const medium = whole.blobs.reduce((a, b) => (a.mean < b.mean ? a : b));
            assert.ok(M.mean < medium.mean + 20, `the blob left is not the medium one: ${JSON.stringify(M)} (medium before ${JSON.stringify(medium)})`);
            await page.waitForFunction(() => location.hash.includes('clip='), null, { timeout: 5000 });
            const linked = await page.evaluate(() => JSON.parse(new URLSearchParams(location.hash.slice(1)).get('clip')));
            const extent = volume.dims.map((d, a) => d * volume.spacing[a]);
            const face = towardsRight ? linked.min[axis] : linked.max[axis];
            assert.ok(Math.abs(face - extent[axis] / 2) < 0.01 * extent[axis], `the link's clip ${JSON.stringify(linked)}, extent ${extent}`);
            // A fresh page on the link: its first view (the hello) carries the box.
            const { context: c2, page: p2 } = await h.newPage(browser, page.url(), { server });
            try {
                await h.withContext(p2, server, async () => {
                    await h.waitForFinal(p2, 0);
                    assert.equal(await p2.isChecked('#clip-enabled'), true, 'the linked page\'s #clip-enabled');
                    const linkedBlobs = await h.blobs(p2, { threshold: 20 });
                    assert.equal(linkedBlobs.blobs.length, 1, `blobs on the linked page: ${JSON.stringify(linkedBlobs.blobs)}`);
                });
            } finally {
                await c2.close();
            }
            // A face pushed past the other by the keyboard stops short of it: the box stays a box.
            n = await h.frameCount(page);
            await page.focus('#clip-min-2');
            await page.keyboard.press('End');
            await h.waitForFinal(page, n, { what: 'after End on a low face' });
            const [lo, hi, max] = await page.$eval('#clip-min-2', (el) => [Number(el.value), Number(document.querySelector('#clip-max-2').value), Number(el.max)]);
            assert.ok(lo < hi && hi === max, `faces after End on the low one: ${lo} and ${hi} of ${max}`);
            await page.waitForFunction(() => { const c = JSON.parse(new URLSearchParams(location.hash.slice(1)).get('clip')); return c && c.min[2] > 0.9 * c.max[2] && c.min[2] < c.max[2]; }, null, { timeout: 5000 });
            n = await h.frameCount(page);
            await page.click('#clip-reset');
            await h.waitForFinal(page, n, { what: 'after #clip-reset' });
            assert.equal((await h.blobs(page, { threshold: 20 })).blobs.length, 2, 'blobs after Reset box');
            assert.equal(await page.isChecked('#clip-enabled'), false, 'Reset box turns the box off');
            await page.waitForFunction(() => !location.hash.includes('clip='), null, { timeout: 5000 });
        });
    });

    // The values the view controls show (null for one the page lacks).
    const controls = (page) => page.evaluate(() => {
        const ids = ['dataset', 'method', 'tf-preset', 'colormap', 'window', 'level', 'tau-interactive', 'tau-still',
            'adaptive', 'frame-budget', 'quality-interactive', 'quality-still', 'lighting', 'preintegration'];
        return Object.fromEntries(ids.map((id) => {
            const el = document.getElementById(id);
            return [id, !el ? null : el.type === 'checkbox' ? el.checked : el.value];
        }));
    });

    // Sets a range (or number) input to another value on its grid and fires input + change.
    const nudge = (page, sel, fraction) => page.$eval(sel, (el, fraction) => {
        const min = Number(el.min || 0), max = Number(el.max || 100);
        const old = el.value;
        el.value = String(min + fraction * (max - min));
        if (el.value === old) el.value = String(min + (1 - fraction) * (max - min));
        el.dispatchEvent(new Event('input', { bubbles: true }));
        el.dispatchEvent(new Event('change', { bubbles: true }));
        return el.value;
    }, fraction);

    async function roundTrip(page, what) {
        await h.waitForFinal(page, 0);
        const url = page.url();
        const original = await h.viewSignature(page);
        const shown = await controls(page);
        assert.ok(!url.includes(TOKEN), 'the token is in the URL');
        const { context, page: p2 } = await h.newPage(browser, url, { server });
        try {
            await h.withContext(p2, server, async () => {
                assert.deepEqual(await controls(p2), shown, `${what}: the controls of the restored view (${url})`);
                const d = h.difference(original, await h.viewSignature(p2));
                if (process.env.SVR_WEB_DEBUG) console.log(`${what}: restored ${h.fmtDiff(d)}`);
                assert.ok(h.sameWithinJpeg(d), `${what}: the restored view's final frame differs from the original's (${h.fmtDiff(d)}) (${url})`);
            });
        } finally {
            await context.close();
        }
    }

    test('the URL state round-trips: a fresh page on page.url() shows the same view and controls', { timeout: 120000 }, async () => {
        // 1: another dataset, an orbit, lighting off, a colour map, the linear method, a τ; done
        // one after the other as a user would, then one settled final frame.
        await withViewer('oriented', async (page) => {
            await h.need(page, '#lighting', '#colormap', '#method', '#tau-still');
            const maps = await page.$$eval('#colormap option', (os) => os.map((o) => o.value));
            const map = maps.find((m) => /viridis/i.test(m)) || maps[1];
            assert.ok(map, `#colormap offers ${JSON.stringify(maps)}`);
            const n = await h.frameCount(page);
            await h.drag(page, { from: [0.2, 0.5], to: [0.5, 0.3], steps: 15, stepMs: 30 });
            await page.click('#lighting');
            await page.selectOption('#colormap', map);
            await page.selectOption('#method', 'linear');
            await nudge(page, '#tau-still', 0.25);
            await h.waitForFinal(page, n);
            await roundTrip(page, 'oriented + orbit + lighting + colour map + linear + tau');
        });
        // 2: the CT, zoomed and panned, another preset, the nearest method.
        await withViewer('ct', async (page) => {
            await h.need(page, '#tf-preset', '#method');
            const n = await h.frameCount(page);
            const box = await page.locator('#view').boundingBox();
            await page.mouse.move(box.x + box.width * 0.35, box.y + box.height / 2);
            await page.mouse.wheel(0, -400);
            await h.drag(page, { from: [0.35, 0.5], to: [0.42, 0.56], steps: 10, stepMs: 30, button: 'right' });
            const preset = (await page.inputValue('#tf-preset')) === 'ct-soft-tissue' ? 'ct-bone' : 'ct-soft-tissue';
            await page.selectOption('#tf-preset', preset);
            await page.selectOption('#method', 'nearest');
            await h.waitForFinal(page, n);
            await roundTrip(page, 'ct + zoom + pan + preset + nearest');
        });
    });

    test('the screenshot is a valid PNG of the final frame, at the frame\'s size', T, async () => {
        await withViewer('ct', async (page) => {
            const attrs = await h.waitForFinal(page, 0);
            await h.need(page, '#screenshot');
            const canvasSig = await h.viewSignature(page);
            const canvas = await page.$eval('#view', (v) => [v.width, v.height]);
            const rendered = page.waitForResponse((r) => r.request().method() === 'POST' && new URL(r.url()).pathname === '/api/v1/render', { timeout: h.TIMEOUT })
                .catch(() => null);
            const [download] = await Promise.all([page.waitForEvent('download', { timeout: h.TIMEOUT }), page.click('#screenshot')]);
            const response = await rendered;
            assert.ok(response, 'the screenshot was not rendered by the server (no POST /api/v1/render)');
            assert.equal(response.status(), 200);
            assert.match(response.headers()['content-type'] || '', /^image\/png/, 'POST /api/v1/render answered');
            const path = await download.path();
            assert.ok(path, `the download failed: ${await download.failure()}`);
            const bytes = readFileSync(path);
            const png = h.readPng(bytes); // signature, IHDR first, IEND last
            assert.ok(png.chunks.includes('IDAT'), `PNG chunks: ${png.chunks.join(' ')}`);
            assert.deepEqual([png.width, png.height], [Number(attrs.width), Number(attrs.height)], 'PNG size vs the final frame (data-width/height)');
            assert.deepEqual([png.width, png.height], canvas, 'PNG size vs the #view canvas');
            assert.match(download.suggestedFilename(), /\.png$/i);
            const d = h.difference(canvasSig, await h.imageSignature(page, bytes));
            if (process.env.SVR_WEB_DEBUG) console.log(`screenshot vs canvas: ${h.fmtDiff(d)}`);
            assert.ok(h.sameWithinJpeg(d), `the PNG differs from the final frame on the canvas (${h.fmtDiff(d)})`);
        });
    });

    test('a stopped and restarted server: the banner says reconnecting, then the picture comes back without a reload', { timeout: 90000 }, async () => {
        const own = await h.Server.start({ data: data.data });
        try {
            await withViewer(null, async (page) => {
                await page.evaluate(() => { window.__svrMarker = 'not reloaded'; });
                let navigations = 0;
                page.on('framenavigated', (f) => { if (f === page.mainFrame()) navigations++; });
                const n0 = await h.frameCount(page);
                await own.stop();
                await page.waitForFunction(() => {
                    const m = document.querySelector('#message');
                    if (!m || m.hidden) return false;
                    const cs = getComputedStyle(m);
                    return cs.display !== 'none' && cs.visibility !== 'hidden' && ['error', 'warning'].includes(m.dataset.kind) &&
                        /reconnect/i.test(m.textContent);
                }, null, { polling: 100, timeout: 15000 }).catch(() => { throw new Error('no #message banner (error/warning) mentioning reconnecting after the server stopped'); });
                await own.restart();
                // A reload would start the frame count again: stop waiting as soon as the marker is gone.
                await page.waitForFunction((n0) => {
                    const v = document.querySelector('#view');
                    return !window.__svrMarker || (v?.dataset.final === 'true' && Number(v.dataset.frames) > n0);
                }, n0, { polling: 100, timeout: 30000 }).catch(() => { throw new Error(`no new final frame within 30 s of the restart (frames before the stop: ${n0})`); });
                assert.equal(await page.evaluate(() => window.__svrMarker), 'not reloaded', 'the page was reloaded');
                await h.waitForFinal(page, n0);
                await h.waitForState(page, 'final');
                assert.match(await text(page, '#status'), /FINAL/);
                assert.equal(await page.evaluate(() => window.__svrMarker), 'not reloaded', 'the page was reloaded');
                assert.equal(navigations, 0, 'the page navigated');
                await page.locator('#message').waitFor({ state: 'hidden', timeout: 10000 })
                    .catch(async () => { throw new Error(`#message still shown after the reconnection: ${await text(page, '#message')}`); });
            }, own);
        } finally {
            await own.stop();
        }
    });

    test('a server restarted with other data: the old dataset is refused, the #dataset menu follows, another dataset shows', { timeout: 90000 }, async () => {
        const only = join(data.root, 'only-oriented');
        cpSync(join(data.data, 'oriented'), join(only, 'oriented'), { recursive: true });
        const own = await h.Server.start({ data: data.data });
        try {
            await withViewer('ct', async (page) => {
                const n = await h.frameCount(page);
                own.options.data = only;
                await own.restart();
                await page.waitForFunction(() => [...document.querySelectorAll('#dataset option')].map((o) => o.value).join() === 'oriented', null, { polling: 100, timeout: 30000 })
                    .catch(async () => { throw new Error(`#dataset still offers ${await page.$$eval('#dataset option', (os) => os.map((o) => o.value).join(', '))} after a restart with only oriented`); });
                await h.waitForFinal(page, n, { timeout: 30000, what: 'after the restart with only oriented' });
                assert.equal(await page.inputValue('#dataset'), 'oriented');
                assert.match(await text(page, '#status-volume'), new RegExp(ORIENTED.dims.join('\\D+')));
            }, own);
        } finally {
            await own.stop();
        }
    });

    test('edits made while the ready is on its way reach the server, and a drag\'s last camera goes before its interaction end', T, async () => {
        // The route holds the server's messages back from the page from the ready on, until the
        // test releases them, and records what the page sends.
        const sent = [];
        let held = [], toPage = null, readyHeld;
        const ready = new Promise((resolve) => { readyHeld = resolve; });
        const setup = (page) => page.routeWebSocket(/\/api\/v1\/stream(\?|$)/, (ws) => {
            const toServer = ws.connectToServer();
            toPage = ws;
            ws.onMessage((m) => { sent.push(JSON.parse(m)); toServer.send(m); });
            toServer.onMessage((m) => {
                if (!held) return ws.send(m);
                held.push(m);
                if (typeof m === 'string' && JSON.parse(m).type === 'ready') readyHeld();
            });
        });
        const { context, page } = await h.newPage(browser, `${server.url}#dataset=ct`, { server, waitFirstFrame: false, setup });
        const views = () => sent.filter((m) => m.type === 'view');
        const names = (ms) => ms.map((m) => (m.type === 'interaction' ? m.state : m.type)).join(' ');
        try {
            await h.withContext(page, server, async () => {
                await within(ready, h.TIMEOUT, 'no ready from the server');
                await h.drag(page, { from: [0.3, 0.5], to: [0.6, 0.45], steps: 8, stepMs: 20 });
                const release = held;
                held = null;
                for (const m of release) toPage.send(m);
                let a = await h.waitForFinal(page, 0, { what: 'after the held ready' });
                assert.ok(views().length > 0, `the drag before the ready sent no view: ${names(sent)}`);
                assert.equal(Number(a.input), views().at(-1).seq, `the final frame is not of the drag's last camera: ${names(sent)}`);

                // The last move and the pointerup in one frame, as a quick release gives them
                // (dispatched in the page: Playwright's mouse takes a round trip per event).
                const n = await h.frameCount(page), from = sent.length;
                await page.evaluate(async () => {
                    const v = document.querySelector('#view'), r = v.getBoundingClientRect();
                    const at = (type, x, buttons) => v.dispatchEvent(new PointerEvent(type, {
                        pointerId: 1, pointerType: 'mouse', isPrimary: true, button: 0, buttons, bubbles: true,
                        clientX: r.left + x * r.width, clientY: r.top + r.height / 2,
                    }));
                    at('pointerdown', 0.3, 1);
                    for (const x of [0.35, 0.4]) {
                        at('pointermove', x, 1);
                        await new Promise((resolve) => requestAnimationFrame(resolve));
                    }
                    at('pointermove', 0.5, 1);
                    at('pointerup', 0.5, 0);
                });
                a = await h.waitForFinal(page, n, { what: 'after a move and a pointerup in one frame' });
                const drag = sent.slice(from);
                assert.equal(names(drag.slice(-1)), 'end', `a message after the interaction end: ${names(drag)}`);
                assert.equal(Number(a.input), views().at(-1).seq, `the final frame is not of the drag's last camera: ${names(drag)}`);
            });
        } finally {
            await context.close();
        }
    });

    test('quick choices in the #dataset menu: the last one wins though an earlier description answers later', T, async () => {
        let answered;
        const slowAnswered = new Promise((resolve) => { answered = resolve; });
        const setup = (page) => page.route('**/api/v1/datasets/labels725', async (route) => {
            await new Promise((resolve) => setTimeout(resolve, 800));
            await route.continue();
            answered();
        });
        const { context, page } = await h.newPage(browser, `${server.url}#dataset=ct`, { server, setup });
        try {
            await h.withContext(page, server, async () => {
                const n = await h.frameCount(page);
                await page.selectOption('#dataset', 'labels725');
                await page.selectOption('#dataset', 'oriented');
                await within(slowAnswered, h.TIMEOUT, 'the labels725 description did not answer');
                await h.waitForFinal(page, n, { what: 'after choosing labels725 then oriented' });
                assert.equal(await page.inputValue('#dataset'), 'oriented', 'the slower, earlier choice won');
                assert.match(await text(page, '#status-volume'), new RegExp(ORIENTED.dims.join('\\D+')));
            });
        } finally {
            await context.close();
        }
    });

    test('a link with malformed values opens a view: a camera the server refuses, a preset without its curves, an unknown method', T, async () => {
        const camera = { position: [1e300, 0, 0], focalPoint: [0, 0, 0], viewUp: [0, 0, 1] };
        const tf = { kind: 'scalar', preset: 'ct-soft-tissue' };
        const hash = `#dataset=ct&camera=${encodeURIComponent(JSON.stringify(camera))}&tf=${encodeURIComponent(JSON.stringify(tf))}&method=bogus&settings=[1]`;
        const { context, page } = await h.newPage(browser, server.url + hash, { server }); // waits for a final frame
        try {
            await h.withContext(page, server, async () => {
                assert.match(await page.$eval('#message', (m) => m.textContent), /camera/, 'no word that the link\'s camera was not used');
                assert.equal(await page.inputValue('#method'), 'split');
                assert.equal(await page.inputValue('#tf-preset'), 'ct-soft-tissue');
                const linked = await page.getAttribute('#tf-editor', 'data-points');
                await h.selectAndSettle(page, '#tf-preset', 'ct-bone');
                await h.selectAndSettle(page, '#tf-preset', 'ct-soft-tissue');
                assert.equal(linked, await page.getAttribute('#tf-editor', 'data-points'), 'the link\'s preset shows another preset\'s curve');
            });
        } finally {
            await context.close();
        }
    });

    test('the label table lists 725 labels, the search narrows them, clearing restores; hide all changes the picture', T, async () => {
        const names = labelNames();
        const count = (q) => names.filter((l) => l.name.toLowerCase().includes(q.toLowerCase())).length;
        const shown = (page) => page.evaluate(() => {
            const m = /(\d+)\D+(\d+)/.exec(document.querySelector('#label-count').textContent) || /(\d+)/.exec(document.querySelector('#label-count').textContent);
            return m ? m.slice(1).map(Number) : [];
        });
        const waitCount = (page, n) => page.waitForFunction((n) => {
            const m = /(\d+)/.exec(document.querySelector('#label-count')?.textContent || '');
            return m && Number(m[1]) === n;
        }, n, { polling: 50, timeout: 10000 }).catch(async () => { throw new Error(`#label-count never said ${n}: "${await text(page, '#label-count')}"`); });
        // The rows shown (a virtual list may keep spare row elements, hidden).
        const rows = (page) => page.$$eval('#label-list .label-row', (rs) => rs.filter((r) => !r.hidden && r.getClientRects().length).map((r) => ({
            value: r.dataset.value, name: r.querySelector('.label-name')?.textContent.trim(),
            parts: ['.label-visible', '.label-swatch', '.label-opacity'].filter((s) => r.querySelector(s)).length,
        })));
        await withViewer('labels725', async (page) => {
            await h.need(page, '#label-panel', '#label-search', '#label-count', '#label-list', '#labels-hide-all');
            await page.locator('#label-panel').waitFor({ state: 'visible' });
            await waitCount(page, LABELS.count);
            assert.ok((await shown(page)).includes(LABELS.count), `#label-count: ${await text(page, '#label-count')}`);
            const all = await rows(page);
            assert.ok(all.length > 0 && all.length <= LABELS.count, `${all.length} rows`);
            assert.ok(all.every((r) => r.parts === 3), 'a row lacks .label-visible, .label-swatch or .label-opacity');
            const firstName = names.find((l) => String(l.value) === all[0].value)?.name;
            assert.ok(firstName && all[0].name.includes(firstName), `the first row (data-value ${all[0].value}) shows "${all[0].name}", not ${firstName}`);

            for (const q of ['hippocampus', 'left_hippocampus', names[303].name]) {
                const n = count(q);
                await page.fill('#label-search', q);
                await waitCount(page, n);
                assert.deepEqual(await shown(page), [n, LABELS.count], `#label-count for "${q}": ${await text(page, '#label-count')}`);
                const rs = await rows(page);
                assert.ok(rs.length >= Math.min(n, 5) && rs.length <= n, `"${q}": ${rs.length} rows for ${n} matches`);
                const wrong = rs.filter((r) => !r.name?.toLowerCase().includes(q.toLowerCase()));
                assert.deepEqual(wrong, [], `"${q}": rows that do not match`);
                if (n === 1) assert.equal(rs[0].value, String(names[303].value));
            }
            await page.fill('#label-search', '');
            await waitCount(page, LABELS.count);
            assert.ok((await rows(page)).length > count('hippocampus'), 'clearing the search did not restore the rows');

            const before = await h.viewSignature(page);
            const n = await h.frameCount(page);
            await page.click('#labels-hide-all');
            await h.waitForFinal(page, n, { what: 'after #labels-hide-all' });
            const d = h.difference(before, await h.viewSignature(page));
            assert.ok(h.differs(d), `hide all did not change the picture (${h.fmtDiff(d)})`);
            const checked = await page.$$eval('#label-list .label-row .label-visible', (cs) => cs.filter((c) => c.checked && !c.closest('.label-row').hidden).length);
            assert.equal(checked, 0, 'rows still checked visible after hide all');
        });
    });

    test('the token prompt: a wrong token is refused with a message, the right one gives a frame, never in the URL', T, async () => {
        const guarded = await h.Server.start({ data: data.data, token: TOKEN });
        try {
            const { context, page } = await h.newPage(browser, guarded.url, { waitFirstFrame: false, server: guarded });
            const urls = [];
            page.on('request', (r) => urls.push(r.url()));
            page.on('websocket', (ws) => urls.push(ws.url()));
            try {
                await h.withContext(page, guarded, async () => {
                    const dialogOpen = () => page.waitForFunction(() => document.querySelector('#token-dialog')?.open === true, null, { polling: 50, timeout: 15000 })
                        .catch(() => { throw new Error('#token-dialog did not open'); });
                    await dialogOpen();
                    // Esc closes a modal dialog; nothing works without the token, so it comes back.
                    await page.evaluate(() => {
                        window.__closes = 0;
                        document.querySelector('#token-dialog').addEventListener('close', () => window.__closes++);
                    });
                    await page.keyboard.press('Escape');
                    await page.waitForFunction(() => window.__closes >= 1 && document.querySelector('#token-dialog').open, null, { polling: 50, timeout: 5000 })
                        .catch(() => { throw new Error('#token-dialog closed with Esc did not come back: the viewer waits on a dialog no one sees'); });
                    for (const wrong of ['wrong-token', 'still-wrong']) {
                        await page.fill('#token-input', wrong);
                        await page.click('#token-submit');
                        await page.waitForFunction(() => {
                            const d = document.querySelector('#token-dialog'), m = document.querySelector('#message');
                            const said = (d?.textContent || '') + ' ' + (m && !m.hidden ? m.textContent : '');
                            return d?.open === true && document.querySelector('#token-input').value === '' &&
                                /wrong|invalid|incorrect|refused|rejected|denied|not accepted|unauthori[sz]ed|401/i.test(said);
                        }, null, { polling: 50, timeout: 15000 }).catch(() => { throw new Error(`after the wrong token "${wrong}" the dialog is not open again with a message saying so`); });
                    }
                    assert.equal(await h.frameCount(page), 0, 'frames drawn with a wrong token');
                    await page.fill('#token-input', TOKEN);
                    await page.click('#token-submit');
                    await h.waitForFinal(page, 0, { what: 'after the right token' });
                    assert.equal(await page.evaluate(() => document.querySelector('#token-dialog').open), false, 'the dialog is still open');
                    for (const u of [page.url(), ...urls])
                        assert.ok(!u.includes(TOKEN) && !decodeURIComponent(u).includes(TOKEN), `the token is in a URL: ${u}`);
                });
            } finally {
                await context.close();
            }
        } finally {
            await guarded.stop();
        }
    });
});
