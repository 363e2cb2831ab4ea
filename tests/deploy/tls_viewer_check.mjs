// TLS at nginx, as a user meets it: the browser viewer opened over https:// in headless
// Chromium (the self-signed certificate accepted, as a user would after the warning) streams
// over wss:// through nginx to a server and shows a final frame; and an https:// render of the
// same proxy gives a PNG. Usage: node tls_viewer_check.mjs https://127.0.0.1:PORT/
import https from 'node:https';
import { loadPlaywright, launchBrowser, waitForState } from '../web/harness.mjs';

const base = process.argv[2];
if (!base?.startsWith('https://')) {
    console.error('usage: node tls_viewer_check.mjs https://127.0.0.1:PORT/');
    process.exit(2);
}

// POST /api/v1/render over https (the certificate is self-signed): status, type, first bytes.
function render(body) {
    return new Promise((resolve, reject) => {
        const request = https.request(new URL('/api/v1/render', base), {
            method: 'POST', rejectUnauthorized: false, timeout: 20000,
            headers: { 'content-type': 'application/json' },
        }, (response) => {
            const chunks = [];
            response.on('data', (c) => chunks.push(c));
            response.on('end', () => resolve({ status: response.statusCode, type: response.headers['content-type'], body: Buffer.concat(chunks) }));
        });
        request.on('timeout', () => request.destroy(new Error('the https render timed out')));
        request.on('error', reject);
        request.end(JSON.stringify(body));
    });
}

const r = await render({ dataset: 'ct', size: [64, 48], format: 'png' });
const png = r.body.subarray(0, 8).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]));
if (r.status !== 200 || r.type !== 'image/png' || !png) {
    console.error(`FAIL: https render: ${r.status} ${r.type} ${r.body.subarray(0, 120)}`);
    process.exit(1);
}
console.log(`https render: 200, ${r.body.length} bytes of PNG`);

const chromium = await loadPlaywright();
const browser = await launchBrowser(chromium);
try {
    const context = await browser.newContext({ ignoreHTTPSErrors: true, viewport: { width: 640, height: 480 } });
    const page = await context.newPage();
    const sockets = [];
    page.on('websocket', (ws) => sockets.push(ws.url()));
    await page.goto(base, { timeout: 20000 });
    await waitForState(page, 'final');
    const wss = sockets.filter((u) => u.startsWith('wss://') && /\/api\/v1\/stream\?session=/.test(u));
    if (!wss.length) throw new Error(`the viewer's stream was not wss:// with a session id: ${JSON.stringify(sockets)}`);
    console.log(`viewer over https: a final frame through ${wss[0].replace(/session=.*/, 'session=...')}`);
} catch (e) {
    console.error(`FAIL: the viewer over https: ${e.message}`);
    process.exitCode = 1;
} finally {
    await browser.close();
}
