// The page in a real browser: headless Chromium (Debian's) driven by playwright-core.
//
//   PLAYWRIGHT=…/playwright-core/index.mjs DROP_IMAGE=shape.png node e2e.mjs DIST OUT [N,N,...]
//
// Serves DIST on localhost and, in the page:
// 1. waits for the canvas and the app, drags the body's top-right particle (it must end under the
//    pointer), presses s and waits until the app reports the body at rest (its `softbody_state()`
//    hook; the same line goes to the console);
// 2. drops a blueprint file and an image on the page, chooses a file in the page's file picker,
//    and saves the scene with ctrl+s as a download;
// 3. reloads: the session (kept in local storage) comes back;
// 4. with $NATIVE_RESULTS ("scene.json=result.json,…", results of `softbody simulate`), runs those
//    scenes headless in the page and compares every particle;
// 5. opens a 3D example scene and waits for it to settle;
// 6. for each N, measures frames per second while a body of about N particles settles
//    (`?particles=N`), written to OUT/web-fps.txt.
// Screenshots go to OUT. Any failure exits non-zero, and so does any error on a page.
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { serve } from "../web/serve.mjs";

// playwright-core is installed outside the source tree: $PLAYWRIGHT names its entry point.
const { chromium } = await import(process.env.PLAYWRIGHT ?? "playwright-core");
const [dist, out, sizes = "10000,100000"] = process.argv.slice(2);
mkdirSync(out, { recursive: true });
const port = 8000 + (process.pid % 1000);
const server = await serve(dist, port);
const url = `http://127.0.0.1:${port}/`;

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  // Closed network: no background connections; software WebGL.
  args: [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
    // Frames as fast as they come, for the measurement (not 60 Hz).
    "--disable-frame-rate-limit",
    "--disable-gpu-vsync",
  ],
});

function fail(message) {
  console.error(`web e2e: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}

/// Drops files (`[{ name, type, text }]` or `{ name, type, b64 }`) on the page's canvas.
async function dropFiles(page, files) {
  await page.evaluate((files) => {
    const data = new DataTransfer();
    for (const f of files) {
      const body = f.b64 ? Uint8Array.from(atob(f.b64), (c) => c.charCodeAt(0)) : f.text;
      data.items.add(new File([body], f.name, { type: f.type }));
    }
    const canvas = document.getElementById("softbody");
    for (const type of ["dragenter", "dragover", "drop"]) {
      canvas.dispatchEvent(new DragEvent(type, { dataTransfer: data, bubbles: true, cancelable: true }));
    }
  }, files);
}

async function open(query = "") {
  const page = await browser.newPage({ viewport: { width: 512, height: 512 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(m.text());
  });
  await page.goto(url + query);
  await page.waitForSelector("canvas#softbody");
  const state = async () => {
    try {
      return JSON.parse(await page.evaluate(() => window.softbody?.softbody_state?.() ?? "{}"));
    } catch {
      return {}; // the page is (re)loading
    }
  };
  const until = async (what, test, seconds) => {
    const end = Date.now() + seconds * 1000;
    for (;;) {
      const s = await state();
      if (test(s)) return s;
      if (Date.now() > end) fail(`${what} within ${seconds} s; last state ${JSON.stringify(s)}; errors ${errors.join(" | ")}`);
      await page.waitForTimeout(100);
    }
  };
  await until("the app running", (s) => s.ready && s.frames > 3, 60);
  return { page, state, until, errors };
}

try {
  // 1. Drag, s, at rest.
  const { page, state, until, errors } = await open();
  const start = await state();
  console.log(`web e2e: the app runs: ${start.particles} particles, ${start.phase}`);
  const [x, y] = start.grab;
  await page.evaluate((i) => window.softbody.softbody_watch(i), start.grab_index);
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) {
    await page.mouse.move(x + 5 * k, y + 4 * k);
    await page.waitForTimeout(20);
  }
  await page.mouse.up();
  const held = await until("the drag deforming the body", (s) => s.phase === "deforming" && s.watched, 10);
  // The grabbed particle went where the pointer was let go.
  const [wx, wy] = held.watched;
  if (Math.hypot(wx - (x + 50), wy - (y + 40)) > 2) fail(`the dragged particle is at ${wx}, ${wy}, the pointer at ${x + 50}, ${y + 40}`);
  await page.screenshot({ path: `${out}/web-deformed.png` });
  await page.keyboard.press("s");
  const rest = await until("the body at rest after s", (s) => s.printed.some((l) => l.startsWith("at rest: ")), 120);
  console.log(`web e2e: ${rest.printed.find((l) => l.startsWith("at rest: "))}`);
  await page.screenshot({ path: `${out}/web.png` });

  // 2. A blueprint file dropped on the page becomes the body.
  await dropFiles(page, [{ name: "ring.txt", type: "text/plain", text: "###\n#.#\n###\n" }]);
  const dropped = await until("the dropped blueprint on screen", (s) => s.particles === 8, 20);
  console.log(`web e2e: dropped ring.txt: ${dropped.particles} particles, "${dropped.status}"`);
  // Files that must be refused keep the body: a scene asking for 2^64 cells, one of 36 million
  // particles, junk bytes named as an image. The page stays alive and says why.
  const huge = `{"dimensions": 3, "mode": "continuous", "steps": 1, "bodies": [{"blueprint": {"builtin": "rectangle", "width": 1, "height": 1, "depth": 18446744073709551615}}]}`;
  const many = `{"steps": 1, "bodies": [${Array(400).fill(`{"blueprint": {"builtin": "rectangle", "width": 300, "height": 300}}`).join(", ")}]}`;
  for (const [name, type, text] of [
    ["huge.json", "application/json", huge],
    ["many.json", "application/json", many],
    ["junk.png", "image/png", "not an image"],
  ]) {
    await dropFiles(page, [{ name, type, text }]);
    const kept = await until(`${name} refused`, (s) => s.status?.includes(name), 20);
    if (kept.particles !== 8) fail(`${name} replaced the body: ${kept.particles} particles`);
    console.log(`web e2e: dropped ${name}: refused, the body kept: "${kept.status}"`);
  }
  // An image dropped on the page becomes a body wearing it as its texture.
  const png = readFileSync(process.env.DROP_IMAGE).toString("base64");
  await dropFiles(page, [{ name: "shape.png", type: "image/png", b64: png }]);
  const image = await until("the dropped image as a body", (s) => s.status?.includes("shape.png"), 20);
  console.log(`web e2e: dropped shape.png: ${image.particles} particles, "${image.status}"`);
  if (image.particles < 100) fail(`the image made ${image.particles} particles`);

  // A file chosen in the page's file picker (the input ctrl+o and the Open button open) opens.
  await page.setInputFiles("#softbody-file", { name: "tee.txt", mimeType: "text/plain", buffer: Buffer.from("###\n.#.\n.#.\n") });
  const picked = await until("the picked blueprint on screen", (s) => s.particles === 5, 20);
  console.log(`web e2e: picked tee.txt with the file picker: ${picked.particles} particles`);

  // ctrl+s saves the scene as a download, which reads back as a scene with that body.
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: 20000 }), page.keyboard.press("Control+s")]);
  const saved = JSON.parse(readFileSync(await download.path(), "utf8"));
  console.log(`web e2e: ctrl+s downloaded ${download.suggestedFilename()}: ${saved.bodies.length} body, ${saved.bodies[0].positions.length} positions`);
  if (saved.bodies[0].positions.length !== 5) fail("the downloaded scene is not the body on screen");
  if (errors.length) fail(`errors on the page: ${errors.join(" | ")}`);

  // Back to the ring for what follows.
  await dropFiles(page, [{ name: "ring.txt", type: "text/plain", text: "###\n#.#\n###\n" }]);
  await until("the ring again", (s) => s.particles === 8, 20);

  // 3. The session is kept in the browser: w (the physical world) is still on after a reload.
  await page.keyboard.press("w");
  await until("the physical world on", (s) => s.physical, 10);
  await page.waitForTimeout(1500);
  await page.reload();
  const back = await until("the page back after a reload", (s) => s.ready && s.frames > 3, 60);
  if (!back.physical) fail(`after a reload the physical world is off: ${JSON.stringify(back)}`);
  console.log(`web e2e: after a reload the session is restored (physical world on, ${back.particles} particles)`);
  await page.close();

  // 4. Every example scene headless in the page and natively: the same core and one maths
  // library (libm) on both platforms, so the same result, bit for bit.
  const m = await open("?particles=1");
  let compared = 0;
  let refused = 0;
  for (const pair of (process.env.NATIVE_RESULTS ?? "").split(",").filter(Boolean)) {
    const [scene, result] = pair.split("=");
    const native = JSON.parse(readFileSync(result, "utf8"));
    const web = JSON.parse(
      await m.page.evaluate(
        ([text, path]) => window.softbody.softbody_simulate(text, path),
        [readFileSync(scene, "utf8"), scene],
      ),
    );
    if (native.rigid_bodies?.length) {
      // Rapier's rigid bodies are not in the web build yet: the page must refuse the scene and
      // say why, at the field.
      if (!web.error?.includes("rigid_bodies") || !web.error.includes("not yet in the web page")) {
        fail(`${scene} in the page: expected the refusal of its rigid bodies, got ${JSON.stringify(web).slice(0, 200)}`);
      }
      refused += 1;
      continue;
    }
    if (web.error) fail(`${scene} in the page: ${web.error}`);
    if (JSON.stringify(web) !== JSON.stringify(native)) {
      let worst = 0;
      native.bodies.forEach((b, i) =>
        b.positions.forEach((p, k) =>
          p.forEach((x, c) => {
            worst = Math.max(worst, Math.abs(x - web.bodies[i].positions[k][c]));
          }),
        ),
      );
      fail(`${scene}: the page's result is not the native one bit for bit (${web.steps} vs ${native.steps} steps, positions differ by up to ${worst})`);
    }
    compared += 1;
  }
  await m.page.close();
  console.log(`web e2e: ${compared} example scenes simulated in the page, every result bit-identical to the native run; ${refused} with rigid bodies refused, as the web build has none yet`);

  // 5. An example scene (embedded in the page), in 3D: it opens in the 3D view and settles.
  const glass = await open("?scene=3d-glass");
  const g = await glass.until("the 3D glass settled", (s) => s.three_d && s.printed.some((l) => l.startsWith("at rest: ")), 120);
  console.log(`web e2e: 3d-glass: ${g.particles} particles in 3D, ${g.printed[0]}`);
  await glass.page.screenshot({ path: `${out}/web-3d.png` });
  if (glass.errors.length) fail(`errors on the 3D page: ${glass.errors.join(" | ")}`);
  await glass.page.close();

  // 6. Frames per second while settling.
  const lines = [];
  for (const n of sizes.split(",").map(Number)) {
    const m = await open(`?particles=${n}`);
    await m.page.waitForTimeout(2000);
    const a = await m.state();
    await m.page.waitForTimeout(8000);
    const b = await m.state();
    const fps = ((b.frames - a.frames) * 1000) / (b.time - a.time);
    lines.push(`${b.particles} ${fps.toFixed(1)}`);
    console.log(`web e2e: ${b.particles} particles: ${fps.toFixed(1)} fps in headless Chromium (${b.phase})`);
    await m.page.close();
  }
  writeFileSync(`${out}/web-fps.txt`, lines.join("\n") + "\n");
} finally {
  await browser.close();
  server.close();
}
