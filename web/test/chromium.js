// Debian's Chromium, headless, driven over the DevTools protocol through a pipe
// (--remote-debugging-pipe: JSON messages separated by NUL on file descriptors 3 and 4), so no
// WebSocket client and no browser download are needed. Also the demo's server on a free port.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = fileURLToPath(new URL('..', import.meta.url));

/** Starts web/server.js on a free port; resolves to {url, close()}. */
export function startServer() {
  return new Promise((resolve, reject) => {
    const server = spawn(process.execPath, [join(web, 'server.js')], { env: { ...process.env, PORT: '0' }, stdio: ['ignore', 'pipe', 'inherit'] });
    server.on('error', reject);
    server.stdout.setEncoding('utf8');
    server.stdout.on('data', (text) => {
      const match = /http:\/\/localhost:(\d+)\//.exec(text);
      if (match) resolve({ url: match[0], close: () => server.kill() });
    });
    server.on('exit', (code) => reject(new Error(`the demo server exited (${code})`)));
  });
}

export class Chromium {
  /** Launches the browser and attaches to its page. */
  static async launch({ executable = process.env.CHROMIUM || '/usr/bin/chromium', width = 1400, height = 900 } = {}) {
    const profile = mkdtempSync(join(tmpdir(), 'meshdenoise-chromium-'));
    // The flags keep a closed network quiet (no background connections) and give WebGL in
    // software (SwiftShader) without a GPU.
    const child = spawn(executable, ['--headless=new', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader',
      '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-extensions', '--mute-audio',
      `--window-size=${width},${height}`, `--user-data-dir=${profile}`, '--remote-debugging-pipe', 'about:blank'],
    { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
    const browser = new Chromium(child, profile);
    const { targetInfos } = await browser.send('Target.getTargets');
    const page = targetInfos.find((target) => target.type === 'page');
    const { sessionId } = await browser.send('Target.attachToTarget', { targetId: page.targetId, flatten: true });
    browser.session = sessionId;
    await browser.send('Runtime.enable', {}, sessionId);
    await browser.send('Page.enable', {}, sessionId);
    return browser;
  }

  constructor(child, profile) {
    this.child = child;
    this.profile = profile;
    this.nextId = 1;
    this.pending = new Map();
    this.errors = []; // uncaught exceptions and console errors of the page
    this.stderr = '';
    this.listeners = [];
    child.stderr.setEncoding('utf8');
    child.stderr.on('data', (text) => { this.stderr = (this.stderr + text).slice(-4000); });
    let buffered = '';
    child.stdio[4].setEncoding('utf8');
    child.stdio[4].on('data', (text) => {
      buffered += text;
      let end;
      while ((end = buffered.indexOf('\0')) >= 0) {
        this.receive(JSON.parse(buffered.slice(0, end)));
        buffered = buffered.slice(end + 1);
      }
    });
    child.on('exit', (code) => {
      for (const { reject } of this.pending.values()) reject(new Error(`chromium exited (${code}): ${this.stderr}`));
      this.pending.clear();
    });
  }

  receive(message) {
    if (message.id !== undefined) {
      const request = this.pending.get(message.id);
      this.pending.delete(message.id);
      if (!request) return;
      if (message.error) request.reject(new Error(`${request.method}: ${message.error.message}`));
      else request.resolve(message.result);
      return;
    }
    if (message.method === 'Runtime.exceptionThrown') {
      const details = message.params.exceptionDetails;
      this.errors.push(details.exception ? details.exception.description : details.text);
    } else if (message.method === 'Runtime.consoleAPICalled' && message.params.type === 'error') {
      this.errors.push(message.params.args.map((arg) => arg.value ?? arg.description).join(' '));
    }
    for (const listener of this.listeners) listener(message);
  }

  /** Sends a DevTools command (to the page's session unless another is given). */
  send(method, params = {}, sessionId = undefined) {
    const id = this.nextId++;
    const message = { id, method, params };
    if (sessionId) message.sessionId = sessionId;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, method });
      this.child.stdio[3].write(`${JSON.stringify(message)}\0`);
    });
  }
  page(method, params = {}) {
    return this.send(method, params, this.session);
  }

  /** Evaluates an expression in the page (awaiting a promise); resolves to its value. */
  async evaluate(expression) {
    const { result, exceptionDetails } = await this.page('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true });
    if (exceptionDetails) throw new Error(`in the page: ${exceptionDetails.exception ? exceptionDetails.exception.description : exceptionDetails.text}`);
    return result.value;
  }

  /** Waits until the expression is truthy in the page; resolves to its value. */
  async waitFor(expression, { timeout = 120000, what = expression } = {}) {
    const until = Date.now() + timeout;
    for (;;) {
      const value = await this.evaluate(expression).catch(() => undefined);
      if (value) return value;
      if (Date.now() > until) throw new Error(`timed out waiting for ${what}`);
      await new Promise((resolve) => setTimeout(resolve, 50));
    }
  }

  /** Loads a URL and waits for its load event. */
  async navigate(url) {
    const loaded = new Promise((resolve) => {
      const listener = (message) => {
        if (message.method === 'Page.loadEventFired') { this.listeners = this.listeners.filter((l) => l !== listener); resolve(); }
      };
      this.listeners.push(listener);
    });
    await this.page('Page.navigate', { url });
    await loaded;
  }

  /** A PNG screenshot of the page, as bytes. */
  async screenshot() {
    const { data } = await this.page('Page.captureScreenshot', { format: 'png' });
    return Buffer.from(data, 'base64');
  }

  async close() {
    const exited = new Promise((resolve) => this.child.once('exit', resolve));
    this.send('Browser.close').catch(() => {});
    const timer = setTimeout(() => this.child.kill('SIGKILL'), 5000);
    await exited;
    clearTimeout(timer);
    rmSync(this.profile, { recursive: true, force: true });
  }
}
