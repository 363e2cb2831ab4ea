// The harness of the viewer's end-to-end tests: the data (built once per run), the real
// svr-server (started, stopped, restarted on the same port), headless Chromium through
// playwright-core, and helpers that read the stream canvas and wait, always bounded, for frames.
import { spawn, execFile } from 'node:child_process';
import { existsSync, mkdtempSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { MIRRORED, writeOrientedNrrd, writeLabelNifti } from './volumes.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '..', '..');
const INSTALL_HINT = 'run scripts/test.sh, which installs them (or: scripts/install-deps.sh test && npm ci --prefix tests/web)';

export const VIEWPORT = { width: 900, height: 650 };
export const TIMEOUT = 20000; // every wait for the viewer or the server
const execFileP = promisify(execFile);

// ---------------------------------------------------------------- the tools --------------------

// The programs under test and the browser, from the environment CTest sets (or the build dir).
export function tools() {
    const bin = (name) => process.env[`SVR_${name.toUpperCase()}`] || join(repo, 'build', 'bin', `svr-${name}`);
    return {
        server: bin('server'),
        preprocess: bin('preprocess'),
        webDir: process.env.SVR_WEB_DIR || join(repo, 'web'),
        chromium: process.env.SVR_CHROMIUM || '/usr/bin/chromium',
    };
}

// Fails (never skips) with what is missing and how to get it.
export async function loadPlaywright() {
    const t = tools();
    for (const [what, path] of [['svr-server', t.server], ['svr-preprocess', t.preprocess]])
        if (!existsSync(path)) throw new Error(`${what} not found at ${path}: build first (scripts/build.sh)`);
    if (!existsSync(join(t.webDir, 'index.html')))
        throw new Error(`the viewer is missing: no ${join(t.webDir, 'index.html')} (SVR_WEB_DIR)`);
    if (!existsSync(t.chromium))
        throw new Error(`Chromium not found at ${t.chromium} (Debian's chromium package; SVR_CHROMIUM overrides): ${INSTALL_HINT}`);
    try {
        return (await import('playwright-core')).chromium;
    } catch (e) {
        throw new Error(`playwright-core is not installed in ${join(here, 'node_modules')}: ${INSTALL_HINT} [${e.message}]`);
    }
}

export async function launchBrowser(chromium) {
    return chromium.launch({
        executablePath: tools().chromium,
        headless: true,
        args: ['--disable-gpu', '--disable-dev-shm-usage', '--no-first-run', '--disable-extensions'],
        timeout: 30000,
    });
}

// ---------------------------------------------------------------- the data ---------------------

// A temp dir with the data folder the servers serve: ct (phantom), oriented and mirrored (NRRD),
// labels725 (NIfTI).
export async function makeData() {
    const t = tools();
    const root = mkdtempSync(join(tmpdir(), 'svr-web-e2e-'));
    const src = join(root, 'src'), data = join(root, 'data');
    mkdirSync(src);
    mkdirSync(data);
    writeOrientedNrrd(join(src, 'oriented.nrrd'));
    writeOrientedNrrd(join(src, 'mirrored.nrrd'), MIRRORED);
    writeLabelNifti(join(src, 'labels725.nii'));
    const build = async (input, name) => {
        try {
            await execFileP(t.preprocess, ['build', input, '-o', join(data, name), '--quiet'], { timeout: 120000 });
        } catch (e) {
            throw new Error(`svr-preprocess build ${input} failed: ${e.stderr || e.message}`);
        }
    };
    const remove = () => rmSync(root, { recursive: true, force: true });
    try {
        await Promise.all([
            build('phantom:ct:96x96x72', 'ct'),
            build(join(src, 'oriented.nrrd'), 'oriented'),
            build(join(src, 'mirrored.nrrd'), 'mirrored'),
            build(join(src, 'labels725.nii'), 'labels725'),
        ]);
    } catch (e) {
        remove();
        throw e;
    }
    return { root, data, remove };
}

// ---------------------------------------------------------------- the server -------------------

// Servers still running when this process ends (a test that forgot one, Ctrl-C) are killed.
const running = new Set();
process.once('exit', () => { for (const p of running) p.kill('SIGKILL'); });
for (const signal of ['SIGINT', 'SIGTERM'])
    process.once(signal, () => { for (const p of running) p.kill('SIGKILL'); process.exit(130); });

export class Server {
    constructor(options) {
        this.options = options; // {data, token, port, extra: more svr-server options}
        this.stderr = [];
        this.proc = null;
        this.url = null;
        this.port = options.port || 0;
    }

    static async start(options) {
        const s = new Server(options);
        await s.#spawn();
        return s;
    }

    async #spawn() {
        const t = tools();
        const args = ['--data', this.options.data, '--listen', `127.0.0.1:${this.port}`, '--backend', 'cpu', '--web', t.webDir,
            '--concurrent-frames', '2'];
        if (this.options.token) args.push('--token', this.options.token);
        args.push(...(this.options.extra ?? [])); // later options win (a benchmark's --backend)
        const env = { ...process.env };
        delete env.SVR_TOKEN; // only --token decides
        const proc = spawn(t.server, args, { stdio: ['ignore', 'pipe', 'pipe'], env });
        this.proc = proc;
        running.add(proc);
        this.exited = new Promise((res) => proc.once('exit', (code, signal) => { running.delete(proc); res({ code, signal }); }));
        proc.stderr.setEncoding('utf8');
        let partial = '';
        proc.stderr.on('data', (chunk) => {
            const lines = (partial + chunk).split('\n');
            partial = lines.pop();
            this.stderr.push(...lines);
            if (this.stderr.length > 400) this.stderr.splice(0, this.stderr.length - 400);
        });
        const line = await new Promise((res, rej) => {
            let out = '';
            const timer = setTimeout(() => rej(new Error(`svr-server printed no first line in 15 s\n${this.stderrTail()}`)), 15000);
            proc.stdout.setEncoding('utf8');
            proc.stdout.on('data', (chunk) => {
                out += chunk;
                const nl = out.indexOf('\n');
                if (nl >= 0) {
                    clearTimeout(timer);
                    res(out.slice(0, nl));
                }
            });
            proc.once('exit', (code, signal) => {
                clearTimeout(timer);
                rej(new Error(`svr-server exited (${code ?? signal}) before listening: ${args.join(' ')}\n${this.stderrTail()}`));
            });
            proc.once('error', (e) => {
                clearTimeout(timer);
                rej(e);
            });
        });
        const m = /^svr-server listening on (http:\/\/[^/]+:(\d+))\/$/.exec(line.trim());
        if (!m) {
            await this.stop();
            throw new Error(`unexpected first line of svr-server: ${JSON.stringify(line)}`);
        }
        this.url = `${m[1]}/`;
        this.port = Number(m[2]);
    }

    // SIGTERM, then wait (the server promises to be gone within 2 s); SIGKILL after 6 s.
    async stop() {
        const proc = this.proc;
        if (!proc || proc.exitCode !== null || proc.signalCode !== null) return;
        proc.kill('SIGTERM');
        const timer = setTimeout(() => proc.kill('SIGKILL'), 6000);
        const r = await this.exited;
        clearTimeout(timer);
        this.lastExit = r;
    }

    // Stops it and starts it again on the same port (the address the page knows).
    async restart() {
        await this.stop();
        await this.#spawn();
    }

    stderrTail(lines = 25) {
        return `--- svr-server stderr (last ${lines} lines) ---\n${this.stderr.slice(-lines).join('\n')}`;
    }

    async api(path, { token } = {}) {
        const headers = token ? { Authorization: `Bearer ${token}` } : {};
        const r = await fetch(new URL(path, this.url), { headers, signal: AbortSignal.timeout(10000) });
        const body = await r.text();
        if (!r.ok) throw new Error(`GET ${path}: ${r.status} ${body}`);
        return JSON.parse(body);
    }
}

// ---------------------------------------------------------------- pages ------------------------

// Installed before the viewer's scripts: records every frame drawn (the #view data attributes)
// and every #status data-state, with times, for the tests and for failure reports.
function recorder() {
    const rec = { frames: [], states: [], lastFrameAt: 0, console: [] };
    window.__svrTest = rec;
    const snap = (el) => ({
        t: performance.now(),
        frames: el.dataset.frames, seq: el.dataset.seq, input: el.dataset.input, kind: el.dataset.kind,
        final: el.dataset.final, method: el.dataset.method, width: el.dataset.width, height: el.dataset.height,
    });
    new MutationObserver((records) => {
        for (const r of records) {
            const el = r.target;
            if (el.id === 'view' && r.attributeName === 'data-frames') {
                rec.frames.push(snap(el));
                if (rec.frames.length > 3000) rec.frames.splice(0, 1000);
                rec.lastFrameAt = performance.now();
            } else if (el.id === 'status' && r.attributeName === 'data-state') {
                rec.states.push({ t: performance.now(), state: el.dataset.state });
            }
        }
    }).observe(document, { subtree: true, attributes: true, attributeFilter: ['data-frames', 'data-state'] });
}

// A fresh context and page on `url`, with the recorder, the console and the page's errors kept;
// `setup(page)` runs before the page loads (routes).
export async function newPage(browser, url, { waitFirstFrame = true, server = null, setup = null } = {}) {
    const context = await browser.newContext({ viewport: VIEWPORT, deviceScaleFactor: 1, acceptDownloads: true });
    context.setDefaultTimeout(TIMEOUT);
    await context.addInitScript(recorder);
    const page = await context.newPage();
    const log = [];
    page.on('console', (m) => log.push(`console.${m.type()}: ${m.text()}`));
    page.on('pageerror', (e) => log.push(`pageerror: ${e.message}`));
    page.on('requestfailed', (r) => log.push(`requestfailed: ${r.method()} ${r.url()} ${r.failure()?.errorText}`));
    page.on('response', (r) => { if (r.status() >= 400) log.push(`http ${r.status()}: ${r.request().method()} ${r.url()}`); });
    page.on('websocket', (ws) => {
        log.push(`websocket open: ${ws.url()}`);
        ws.on('framereceived', (f) => { if (typeof f.payload === 'string') log.push(`ws <- ${f.payload.slice(0, 240)}`); });
        ws.on('socketerror', (e) => log.push(`websocket error: ${e}`));
        ws.on('close', () => log.push('websocket closed'));
    });
    page.__log = log;
    try {
        if (setup) await setup(page);
        await page.goto(url, { waitUntil: 'load' });
        if (waitFirstFrame) await withContext(page, server, () => waitForFinal(page, 0));
    } catch (e) {
        await context.close();
        throw e;
    }
    return { context, page };
}

// What the page looked like, for a failure message.
export async function pageContext(page, server) {
    let state = {};
    try {
        state = await page.evaluate(() => {
            const q = (s) => document.querySelector(s);
            const v = q('#view'), st = q('#status'), msg = q('#message');
            const rec = window.__svrTest || { frames: [], states: [] };
            return {
                url: location.href.replace(/#.*/, '#…'),
                status: st ? `[${st.dataset.state}] ${st.textContent.replace(/\s+/g, ' ').trim()}` : '(no #status)',
                message: msg ? `[${msg.dataset.kind}${msg.hidden ? ', hidden' : ''}] ${msg.textContent.replace(/\s+/g, ' ').trim()}` : '(no #message)',
                view: v ? { ...v.dataset, canvas: `${v.width}x${v.height}` } : '(no #view)',
                lastFrames: rec.frames.slice(-6).map((f) => `#${f.frames} seq ${f.seq} in ${f.input} ${f.kind} final=${f.final} ${f.method} ${f.width}x${f.height}`),
                states: rec.states.slice(-10).map((s) => s.state).join(' > '),
            };
        });
    } catch (e) {
        state = { error: `page unreadable: ${e.message}` };
    }
    const lines = [
        '--- viewer ---',
        JSON.stringify(state, null, 1),
        '--- page log (last 15) ---',
        ...(page.__log || []).slice(-15),
    ];
    if (server) lines.push(server.stderrTail());
    return lines.join('\n');
}

// Runs `fn`; on a failure, the error gets the page's context (and the server's stderr tail).
export async function withContext(page, server, fn) {
    try {
        return await fn();
    } catch (e) {
        e.message += `\n${await pageContext(page, server)}`;
        throw e;
    }
}

export async function frameCount(page) {
    return page.evaluate(() => Number(document.querySelector('#view')?.dataset.frames || 0));
}

export async function viewAttrs(page) {
    return page.evaluate(() => ({ ...document.querySelector('#view').dataset }));
}

// Waits until a final frame newer than frame count `after` is drawn and nothing has been drawn
// for `quietMs` (the final frame is the last one for the last input: a settled view). With
// `allowSame`, an already-settled final frame also counts once `sameMs` passed without a frame
// (for an action that may not change the view). Returns the #view attributes.
export async function waitForFinal(page, after, { quietMs = 400, timeout = TIMEOUT, allowSame = false, sameMs = 1500, what = '' } = {}) {
    const t0 = await page.evaluate(() => performance.now());
    try {
        await page.waitForFunction(({ after, quietMs, allowSame, sameMs, t0 }) => {
            const v = document.querySelector('#view');
            const rec = window.__svrTest;
            if (!v || !rec) return false;
            const now = performance.now();
            const quiet = now - rec.lastFrameAt >= quietMs;
            if (v.dataset.final !== 'true' || !quiet) return false;
            return Number(v.dataset.frames) > after || (allowSame && now - t0 >= sameMs);
        }, { after, quietMs, allowSame, sameMs, t0 }, { polling: 50, timeout });
    } catch (e) {
        throw new Error(`${what ? `${what}: ` : ''}no settled final frame after frame ${after} within ${timeout} ms (${e.message.split('\n')[0]})`);
    }
    return viewAttrs(page);
}

export async function waitForState(page, state, timeout = TIMEOUT) {
    await page.waitForFunction((s) => document.querySelector('#status')?.dataset.state === s, state, { polling: 50, timeout })
        .catch(() => { throw new Error(`#status data-state never became '${state}' within ${timeout} ms`); });
}

// ---------------------------------------------------------------- pixels -----------------------

// A signature of an image: its mean RGB in a grid of cells (GRID x GRID*h/w), plus statistics.
// In the page: `source` is 'view' (the #view canvas) or a base64 PNG/JPEG, drawn at the
// canvas's size so the two compare cell by cell.
async function signatureIn(page, source) {
    return page.evaluate(async (source) => {
        const v = document.querySelector('#view');
        let w = v.width, h = v.height, data;
        if (source === 'view') {
            const ctx = v.getContext('2d');
            if (!ctx) throw new Error('#view has no 2D context');
            data = ctx.getImageData(0, 0, w, h).data;
        } else {
            const bytes = Uint8Array.from(atob(source), (c) => c.charCodeAt(0));
            const bmp = await createImageBitmap(new Blob([bytes]));
            const c = new OffscreenCanvas(w, h);
            const ctx = c.getContext('2d');
            ctx.drawImage(bmp, 0, 0, w, h);
            data = ctx.getImageData(0, 0, w, h).data;
        }
        const gw = 90, gh = Math.max(1, Math.round((90 * h) / w));
        const cells = new Float64Array(gw * gh * 3), counts = new Float64Array(gw * gh);
        let sum = 0, sum2 = 0, bx = 0, by = 0, bn = 0;
        for (let y = 0; y < h; ++y) {
            const cy = Math.min(gh - 1, Math.floor((y * gh) / h));
            for (let x = 0; x < w; ++x) {
                const i = 4 * (y * w + x), cx = Math.min(gw - 1, Math.floor((x * gw) / w));
                const c = cy * gw + cx;
                cells[3 * c] += data[i]; cells[3 * c + 1] += data[i + 1]; cells[3 * c + 2] += data[i + 2];
                counts[c]++;
                const l = 0.299 * data[i] + 0.587 * data[i + 1] + 0.114 * data[i + 2];
                sum += l; sum2 += l * l;
                if (l > 128) { bx += x; by += y; bn++; }
            }
        }
        for (let c = 0; c < gw * gh; ++c) for (let k = 0; k < 3; ++k) cells[3 * c + k] /= counts[c] || 1;
        const n = w * h, mean = sum / n;
        return {
            width: w, height: h, gw, gh, cells: Array.from(cells, (x) => Math.round(x * 10) / 10),
            mean, std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)),
            bright: bn, centroid: bn ? [bx / bn, by / bn] : null,
        };
    }, source);
}

export const viewSignature = (page) => signatureIn(page, 'view');
export const imageSignature = (page, bytes) => signatureIn(page, Buffer.from(bytes).toString('base64'));

// How two signatures differ: the mean absolute difference per channel of the cells (0..255),
// the fraction of cells where some channel differs by more than 20, and that fraction among
// the cells that show something (some channel above 12 in either picture).
export function difference(a, b) {
    if (a.width !== b.width || a.height !== b.height) return { mean: Infinity, changed: 1, changedShown: 1, note: `sizes ${a.width}x${a.height} vs ${b.width}x${b.height}` };
    let s = 0, changed = 0, shown = 0;
    const n = a.cells.length / 3;
    for (let c = 0; c < n; ++c) {
        let m = 0, lit = 0;
        for (let k = 0; k < 3; ++k) {
            const d = Math.abs(a.cells[3 * c + k] - b.cells[3 * c + k]);
            s += d;
            m = Math.max(m, d);
            lit = Math.max(lit, a.cells[3 * c + k], b.cells[3 * c + k]);
        }
        if (lit > 12) shown++;
        if (m > 20) changed++;
    }
    return { mean: s / (3 * n), changed: changed / n, changedShown: shown ? changed / shown : 0 };
}

export const fmtDiff = (d) => `mean |diff| ${d.mean.toFixed(2)}, ${(100 * d.changed).toFixed(1)}% of cells changed, ${(100 * d.changedShown).toFixed(1)}% of those showing something${d.note ? ` (${d.note})` : ''}`;
// The server's frames are deterministic (the same view gives the same JPEG), so small changes
// count as different; "the same" allows for JPEG against PNG (the screenshot).
export const differs = (d) => d.mean > 0.5 || d.changed > 0.003;
export const sameWithinJpeg = (d) => d.mean < 1.5 && d.changed < 0.005 && d.changedShown < 0.03;

// The connected bright areas of #view (luminance > threshold, 4-connected, at least minArea
// pixels), largest first: area, centroid (image x right, y down), max and mean luminance.
export async function blobs(page, { threshold = 40, minArea = 30 } = {}) {
    return page.evaluate(({ threshold, minArea }) => {
        const v = document.querySelector('#view');
        const w = v.width, h = v.height;
        const d = v.getContext('2d').getImageData(0, 0, w, h).data;
        const lum = new Float32Array(w * h);
        for (let i = 0; i < w * h; ++i) lum[i] = 0.299 * d[4 * i] + 0.587 * d[4 * i + 1] + 0.114 * d[4 * i + 2];
        const label = new Int32Array(w * h);
        const stack = new Int32Array(w * h);
        const out = [];
        let next = 0;
        for (let s = 0; s < w * h; ++s) {
            if (label[s] || lum[s] <= threshold) continue;
            const id = ++next;
            let top = 0, area = 0, sx = 0, sy = 0, max = 0, sum = 0;
            stack[top++] = s;
            label[s] = id;
            while (top) {
                const p = stack[--top];
                const x = p % w, y = (p - x) / w;
                area++; sx += x; sy += y; sum += lum[p]; max = Math.max(max, lum[p]);
                const nb = [x > 0 ? p - 1 : -1, x < w - 1 ? p + 1 : -1, y > 0 ? p - w : -1, y < h - 1 ? p + w : -1];
                for (const q of nb) if (q >= 0 && !label[q] && lum[q] > threshold) { label[q] = id; stack[top++] = q; }
            }
            if (area >= minArea) out.push({ area, x: sx / area, y: sy / area, max, mean: sum / area });
        }
        out.sort((a, b) => b.area - a.area);
        return { width: w, height: h, blobs: out };
    }, { threshold, minArea });
}

// ---------------------------------------------------------------- input ------------------------

// A mouse drag on `selector` from/to fractions of its box, in `steps` moves `stepMs` apart.
export async function drag(page, { selector = '#view', from = [0.5, 0.5], to = [0.7, 0.5], steps = 20, stepMs = 30, button = 'left', modifiers = [] } = {}) {
    await need(page, selector);
    const box = await page.locator(selector).boundingBox();
    if (!box) throw new Error(`${selector} has no box to drag on`);
    const at = (f) => [box.x + f[0] * box.width, box.y + f[1] * box.height];
    const [x0, y0] = at(from), [x1, y1] = at(to);
    for (const m of modifiers) await page.keyboard.down(m);
    await page.mouse.move(x0, y0);
    await page.mouse.down({ button });
    for (let i = 1; i <= steps; ++i) {
        await page.mouse.move(x0 + ((x1 - x0) * i) / steps, y0 + ((y1 - y0) * i) / steps);
        await page.waitForTimeout(stepMs);
    }
    await page.mouse.up({ button });
    for (const m of modifiers) await page.keyboard.up(m);
}

// Waits (briefly) for an element of the DOM contract; fails saying which one is missing.
export async function need(page, ...selectors) {
    for (const s of selectors)
        await page.waitForSelector(s, { state: 'attached', timeout: 5000 })
            .catch(() => { throw new Error(`the viewer has no ${s} (DOM contract)`); });
}

// Selects `value` in a <select> and waits for the settled final frame it causes.
export async function selectAndSettle(page, selector, value, opts) {
    await need(page, selector);
    const before = await frameCount(page);
    await page.selectOption(selector, value);
    return waitForFinal(page, before, { what: `after choosing ${value} in ${selector}`, ...opts });
}

// Opens the viewer and makes `dataset` current (through #dataset when it is not the default).
export async function openDataset(browser, server, dataset) {
    const { context, page } = await newPage(browser, server.url, { server });
    try {
        await withContext(page, server, async () => {
            await page.waitForSelector(`#dataset option[value="${dataset}"]`, { state: 'attached' });
            if ((await page.inputValue('#dataset')) !== dataset) await selectAndSettle(page, '#dataset', dataset);
        });
    } catch (e) {
        await context.close();
        throw e;
    }
    return { context, page };
}

export function readPng(bytes) {
    const b = Buffer.from(bytes);
    const sig = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    if (b.length < 8 || !b.subarray(0, 8).equals(sig)) throw new Error(`not a PNG: starts with ${b.subarray(0, 8).toString('hex')}`);
    const chunks = [];
    let at = 8;
    while (at + 12 <= b.length) {
        const len = b.readUInt32BE(at), type = b.toString('latin1', at + 4, at + 8);
        if (at + 12 + len > b.length) throw new Error(`PNG chunk ${type} runs past the end`);
        chunks.push({ type, data: b.subarray(at + 8, at + 8 + len) });
        at += 12 + len;
        if (type === 'IEND') break;
    }
    if (chunks[0]?.type !== 'IHDR') throw new Error('PNG does not start with IHDR');
    if (chunks[chunks.length - 1].type !== 'IEND') throw new Error('PNG has no IEND');
    if (at !== b.length) throw new Error(`PNG has ${b.length - at} bytes after IEND`);
    const ihdr = chunks[0].data;
    return { width: ihdr.readUInt32BE(0), height: ihdr.readUInt32BE(4), bitDepth: ihdr[8], colorType: ihdr[9], chunks: chunks.map((c) => c.type) };
}

