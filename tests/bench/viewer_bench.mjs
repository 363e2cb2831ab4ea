// The browser viewer under a drag, as a user sees it: headless Chromium (Debian's chromium,
// playwright-core from tests/web) against the real svr-server, a left drag of --seconds at
// 60 pointer moves per second, then the release. Prints frames drawn per second while dragging,
// the input-to-screen latency of the frames drawn (the viewer's own figure: performance.now()
// at draw minus the time the input was sent, echoed by the server), and the time from the
// release to the final frame on screen.
//   node tests/bench/viewer_bench.mjs [--seconds 5] [--window 1200x800] [--backend cpu]
//        [--dataset phantom:ct:256x256x200] [--runs 3]
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { execFileSync } from 'node:child_process';
import * as h from '../web/harness.mjs';

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, a, i, all) => {
    if (a.startsWith('--')) pairs.push([a.slice(2), all[i + 1]]);
    return pairs;
}, []));
const seconds = Number(args.seconds ?? 5);
const runs = Number(args.runs ?? 3);
const [winW, winH] = (args.window ?? '1200x800').split('x').map(Number);
const spec = args.dataset ?? 'phantom:ct:256x256x200';
const backend = args.backend ?? 'cpu';
if (!(seconds > 0 && runs > 0 && winW > 0 && winH > 0)) {
    console.error('viewer_bench: --seconds, --runs and --window WxH must be positive');
    process.exit(2);
}

const pct = (values, p) => {
    if (!values.length) return NaN;
    const s = [...values].sort((a, b) => a - b);
    return s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))];
};

const chromium = await h.loadPlaywright();
const tools = h.tools();
const work = mkdtempSync(join(tmpdir(), 'svr-viewer-bench-'));
let server, browser;
try {
    execFileSync(tools.preprocess, ['build', spec, '-o', join(work, 'data', 'vol'), '--quiet']);
    server = await h.Server.start({ data: join(work, 'data'), extra: ['--backend', backend] });
    browser = await h.launchBrowser(chromium);
    const rows = [];
    for (let run = 0; run < runs; ++run) {
        const context = await browser.newContext({ viewport: { width: winW, height: winH } });
        const page = await context.newPage();
        await page.goto(`${server.url}#dataset=vol`);
        await page.waitForFunction(() => document.getElementById('view').dataset.final === 'true', null, { timeout: 120000 });
        // Every frame drawn: its kind and the latency the status line computed for it.
        await page.evaluate(() => {
            const view = document.getElementById('view');
            window.benchFrames = [];
            new MutationObserver(() => {
                const latency = parseFloat(document.getElementById('status-latency').textContent);
                window.benchFrames.push({ t: performance.now(), kind: view.dataset.kind, latency });
            }).observe(view, { attributes: true, attributeFilter: ['data-frames'] });
        });
        const box = await page.locator('#view').boundingBox();
        const cx = box.x + box.width * 0.5, cy = box.y + box.height * 0.5, r = box.height * 0.25;
        await page.mouse.move(cx + r, cy);
        await page.mouse.down();
        const start = await page.evaluate(() => performance.now());
        const moves = Math.round(seconds * 60);
        for (let i = 1; i <= moves; ++i) {
            const a = (2 * Math.PI * i) / 120;
            await page.mouse.move(cx + r * Math.cos(a), cy + r * Math.sin(a));
            await page.waitForTimeout(1000 / 60);
        }
        const release = await page.evaluate(() => performance.now());
        await page.mouse.up();
        await page.waitForFunction((t) => window.benchFrames.some((f) => f.t > t && f.kind === 'final'), release, { timeout: 120000 });
        const frames = await page.evaluate(() => window.benchFrames);
        const during = frames.filter((f) => f.t >= start && f.t <= release);
        const interactive = during.filter((f) => f.kind === 'interactive' && Number.isFinite(f.latency));
        const final = frames.find((f) => f.t > release && f.kind === 'final');
        const size = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
        rows.push({
            size: `${size[0]}x${size[1]}`,
            fps: during.length / ((release - start) / 1000),
            p50: pct(interactive.map((f) => f.latency), 50),
            p95: pct(interactive.map((f) => f.latency), 95),
            max: pct(interactive.map((f) => f.latency), 100),
            final: final.t - release,
        });
        await context.close();
    }
    console.log(`viewer_bench: ${spec}, ${backend} backend, window ${winW}x${winH}, ${seconds} s drags, ${runs} runs`);
    console.log('run   canvas       frames/s   latency p50 ms   p95 ms   max ms   release to final ms');
    rows.forEach((r, i) => console.log(
        `${String(i + 1).padStart(3)}   ${r.size.padEnd(11)} ${r.fps.toFixed(1).padStart(9)} ${r.p50.toFixed(0).padStart(16)} ${r.p95.toFixed(0).padStart(8)} ${r.max.toFixed(0).padStart(8)} ${r.final.toFixed(0).padStart(21)}`));
} finally {
    await browser?.close().catch(() => {});
    await server?.stop();
    rmSync(work, { recursive: true, force: true });
}
