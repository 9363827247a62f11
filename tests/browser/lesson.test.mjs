// The Lesson and the Challenge as a lecturer, a student and a class use
// them: the newcomer's first screen, a clicker's walk through a lesson, a
// prediction revealed, a challenge round scored against greedy with the
// class's link, axe-core on both screens at a projector window and a phone.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { contactsDone, openApp, output, root, useBrowser } from './harness.mjs';

const env = useBrowser();

const step = (page) => page.locator('[data-lesson-step]').getAttribute('data-lesson-step').then(Number);
const count = (page) => page.locator('#lesson-count').textContent();
/** The page with the focus on nothing: the presenter's keys go to the lesson. */
const blur = (page) => page.evaluate(() => document.activeElement?.blur());

test('a newcomer opens the Lesson: the scene, the states, P and its first step; the Lab holds the rest', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url, { screen: null });
  assert.equal(await page.evaluate(() => document.documentElement.dataset.screen), 'lesson');
  assert.equal(await step(page), 1);
  assert.match(await page.locator('#lesson-live').textContent(), /Before the first contact.*no state is determined/s);
  for (const id of ['#scene', '#states', '#lesson-matrix']) assert.ok(await page.locator(id).isVisible(), id);
  for (const id of ['#mc-run', '#race', '#inside-open', '#settings', '#preset-seq1', '#next']) assert.ok(!(await page.locator(id).isVisible()), `${id} is the Lab's`);
  assert.equal(await page.getByRole('button', { name: 'Lesson', exact: true }).getAttribute('aria-pressed'), 'true');
  await page.getByRole('button', { name: 'Lab', exact: true }).click();
  for (const id of ['#mc-run', '#race', '#inside-open', '#preset-seq1', '#next']) assert.ok(await page.locator(id).isVisible(), `${id} in the Lab`);
  assert.ok(!(await page.locator('#lesson').isVisible()));
  // The choice is kept: the next visit opens the Lab.
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.equal(await page.evaluate(() => document.documentElement.dataset.screen), 'lab');
  assert.deepEqual(problems, []);
  await page.close();
});

test('a clicker walks the lesson with PageDown and PageUp; it waits, and keys pressed on a control stay the control\'s', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?lesson&projector`, { viewport: { width: 1280, height: 590 } });
  await blur(page);
  assert.equal(await count(page), 'Step 1 of 9');
  const seen = [];
  for (let n = 2; n <= 9; n++) {
    await page.keyboard.press('PageDown');
    assert.equal(await step(page), n);
    seen.push(await page.locator('[data-lesson-step]').textContent());
    // One element carries the step, inside one live region.
    assert.equal(await page.locator('[data-lesson-step]').count(), 1);
    // P shows whole beside every step's words (at contact 1 its z row was 18 px short).
    const over = await page.evaluate(() => { const b = document.querySelector('.lesson-matrix-box'); return [b.scrollHeight - b.clientHeight, b.scrollWidth - b.clientWidth]; });
    assert.ok(over[0] <= 1 && over[1] <= 1, `step ${n}: P overflows its box by ${over} px`);
  }
  assert.match(seen[2], /Contact 2 · after the Turn 180°.*sees α − β \+ γ where contact 1 saw α \+ β \+ γ.*β is half their difference/s);
  assert.match(seen.at(-1), /Identified.*every σ is within its tolerance/s);
  await page.screenshot({ path: join(output, 'lesson-1280x590-projector-identified.png') });
  assert.equal(await page.locator('#lesson-next').isDisabled(), true);
  await page.keyboard.press('PageDown');
  assert.equal(await step(page), 9, 'no step after the last');
  for (const n of [8, 7, 6]) {
    await page.keyboard.press('PageUp');
    assert.equal(await step(page), n);
  }
  await page.keyboard.press('ArrowLeft');
  assert.equal(await step(page), 5);
  await page.keyboard.press('ArrowRight');
  assert.equal(await step(page), 6);
  await page.keyboard.press(' ');
  assert.equal(await step(page), 7, 'Space on the page goes on');
  // It waits for the presenter: nothing moves on by itself.
  await page.waitForTimeout(1500);
  assert.equal(await step(page), 7);
  // Space on a focused button presses that button (Back), not the lesson's Next.
  await page.locator('#lesson-prev').focus();
  await page.keyboard.press(' ');
  assert.equal(await step(page), 6);
  // A prediction ticked with the mouse keeps the focus on its box; the
  // clicker's PageDown still goes on (step 5 asks before contact 3).
  await page.keyboard.press('PageUp');
  assert.equal(await step(page), 5);
  await page.locator('#lesson-choices input').first().click();
  assert.equal(await page.evaluate(() => document.activeElement.type), 'checkbox');
  await page.keyboard.press('PageDown');
  assert.equal(await step(page), 6);
  await page.keyboard.press('PageUp');
  assert.equal(await step(page), 5);
  await page.keyboard.press('PageDown');
  // An arrow in the run's drop-down is the drop-down's: it chooses the next
  // run, which the lesson tells from its first step.
  await page.locator('#lesson-source').focus();
  await page.keyboard.press('ArrowDown');
  assert.equal(await page.locator('#lesson-source').inputValue(), 'paper-seq2');
  assert.equal(await step(page), 1);
  assert.match(await page.locator('#lesson-live').textContent(), /Before the first contact/);
  // Home and End.
  await blur(page);
  await page.keyboard.press('Home');
  assert.equal(await step(page), 1);
  await page.keyboard.press('End');
  assert.equal(await step(page), 9);
  // The Lab's shortcuts do not run the lesson's run away: N makes no contact.
  await page.keyboard.press('Home');
  await page.keyboard.press('n');
  assert.equal(await step(page), 1);
  assert.match(await page.locator('#scene').getAttribute('aria-label'), /.+/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the step names its P entries, marked and printed at 18 px or more in projector mode', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?lesson&projector`, { viewport: { width: 1280, height: 590 } });
  await page.locator('#lesson-next').click();
  assert.equal(await step(page), 2);
  const named = await page.locator('#lesson-matrix td.named').allTextContents();
  assert.ok(named.includes('−0.50') && named.includes('8.17'), named.join(' '));
  assert.match(await page.locator('#lesson-cite').textContent(), /Fig\. 5 · eqs\. 14, 15/);
  const sizes = await page.evaluate(() => [...document.querySelectorAll('#lesson-live p, #lesson-live h3, #lesson-matrix td, #lesson-matrix th, #lesson-cite, .lesson-head button')]
    .map((e) => parseFloat(getComputedStyle(e).fontSize)));
  assert.ok(Math.min(...sizes) >= 18, `the smallest lesson text is ${Math.min(...sizes)} px`);
  // The states it names are marked in the states strip.
  assert.ok(await page.locator('#states li.named').count() >= 3);
  // The whole matrix fits its box: no column cut.
  const fits = await page.evaluate(() => { const b = document.querySelector('.lesson-matrix-box'); return b.scrollWidth <= b.clientWidth + 1; });
  assert.ok(fits, 'P fits its box at 1280×590');
  // The README's first screenshot: the step after the Turn.
  await page.locator('#lesson-next').click();
  await page.locator('#lesson-next').click();
  assert.equal(await step(page), 4);
  // In a projector's short window the scene and the traces keep the height
  // below the narration (they were 136 and 156 px tall beside P and over
  // the states), and P and the states fit their boxes.
  const boxes = await page.evaluate(() => {
    const size = (id) => document.getElementById(id).getBoundingClientRect();
    const fit = (sel) => [...document.querySelectorAll(sel)].every((b) => b.scrollHeight <= b.clientHeight + 1 && b.scrollWidth <= b.clientWidth + 1);
    return { scene: size('scene').height, traces: size('traces').height, fit: fit('.lesson-matrix-box, #states li'), bottom: size('main').bottom };
  });
  assert.ok(boxes.scene >= 200 && boxes.traces >= 200, JSON.stringify(boxes));
  assert.ok(boxes.fit, 'P and each state fit their boxes');
  assert.ok(boxes.bottom <= 590, `the screen's panels reach down to ${boxes.bottom} px`);
  await page.waitForFunction(() => document.getElementById('scene-caption').textContent.startsWith('Contact 2'));
  await page.screenshot({ path: join(output, 'lesson-1280x590-projector.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

test('one move at a time: the Tilt first separates y from z, and no step claims one of the paper\'s figures', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?lesson`);
  await page.selectOption('#lesson-source', 'each-move');
  await page.waitForFunction(() => document.getElementById('lesson-count').textContent === 'Step 1 of 9');
  await blur(page);
  for (let n = 2; n <= 4; n++) await page.keyboard.press('PageDown');
  await page.waitForFunction(() => document.querySelector('[data-lesson-step]').dataset.lessonStep === '4');
  assert.equal(await page.locator('#lesson-live h3').textContent(), 'Contact 2 · after the Tilt +26°');
  assert.match(await page.locator('#lesson-live p').textContent(), /adds no angle information.*so y and z separate/);
  assert.equal(await page.locator('#lesson-cite').textContent(), 'The paper: eq. 14');
  assert.deepEqual(await page.locator('#states li.named').evaluateAll((l) => l.map((e) => e.dataset.key)), ['y', 'z']);
  // Once the move's animation is over, the scene says where it led.
  await page.waitForFunction(() => document.getElementById('scene-caption').textContent.startsWith('Contact 2 · after Tilt +26°'));
  assert.deepEqual(problems, []);
  await page.close();
});

test('predict, then reveal: each guess is marked with its reason', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?lesson`);
  await page.locator('#lesson-next').click();
  await page.locator('#lesson-next').click();
  assert.equal(await step(page), 3);
  assert.ok(await page.locator('#lesson-predict').isVisible());
  const choices = await page.locator('#lesson-choices label').allTextContents();
  assert.deepEqual(choices.map((c) => c.trim()), ['α', 'β', 'γ', 'y', 'z']);
  await page.getByLabel('β', { exact: true }).check();
  await page.getByRole('button', { name: 'Reveal' }).click();
  assert.equal(await step(page), 4);
  const verdicts = await page.locator('#lesson-verdicts li').evaluateAll((lis) => lis.map((li) => [li.querySelector('strong').textContent, li.dataset.right]));
  // After the Turn: β, y and z determined, α and γ not.
  assert.deepEqual(verdicts, [['α', 'true'], ['β', 'true'], ['γ', 'true'], ['y', 'false'], ['z', 'false']]);
  assert.match(await page.locator('#lesson-verdicts').textContent(), /β determined \(you said it would be\): β is half their difference/);
  assert.equal(await page.locator('#lesson-score').textContent(), '3 of 5 predictions right.');
  // Back and on again without ticking: no verdicts.
  await page.locator('#lesson-prev').click();
  await page.locator('#lesson-next').click();
  assert.equal(await page.locator('#lesson-verdicts').isVisible(), false);
  assert.deepEqual(problems, []);
  await page.close();
});

test('going on by itself, the lesson goes on from a contact and stops at each question until Reveal', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?lesson`);
  await page.locator('#lesson-next').click();
  assert.equal(await step(page), 2);
  await page.getByLabel('Go on by itself').check();
  assert.equal(await page.locator('#lesson-waits').isVisible(), false, 'no question at a contact');
  // From contact 1 it goes on by itself to the question before the Turn, and says that it waits there.
  await page.waitForFunction(() => document.querySelector('[data-lesson-step]').dataset.lessonStep === '3', null, { timeout: 30000 });
  assert.ok(await page.locator('#lesson-predict').isVisible());
  assert.ok(await page.locator('#lesson-waits').isVisible(), 'the wait for Reveal is shown');
  await page.getByRole('button', { name: 'Reveal' }).click();
  assert.equal(await step(page), 4);
  assert.equal(await page.locator('#lesson-waits').isVisible(), false);
  await page.getByLabel('Go on by itself').uncheck();
  assert.deepEqual(problems, []);
  await page.close();
});

test('after Reveal at a projector\'s short window the verdicts scroll in the lesson\'s panel, and the scene and the traces keep their height', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?lesson&projector`, { viewport: { width: 1280, height: 590 } });
  await page.locator('#lesson-next').click();
  await page.locator('#lesson-next').click();
  await page.getByLabel('β', { exact: true }).check();
  await page.getByRole('button', { name: 'Reveal' }).click();
  assert.equal(await step(page), 4);
  const sizes = await page.evaluate(() => {
    const h = (id) => document.getElementById(id).getBoundingClientRect().height;
    const panel = document.getElementById('lesson');
    return { traces: h('traces'), scene: h('scene'), scrolls: panel.scrollHeight > panel.clientHeight };
  });
  // Before, the narration and the verdicts took the screen: traces 4 px, scene 0 px.
  assert.ok(sizes.traces >= 150 && sizes.scene >= 150, JSON.stringify(sizes));
  assert.ok(sizes.scrolls, 'the verdicts scroll inside the panel');
  assert.deepEqual(problems, []);
  await page.close();
});

test('on a phone the Challenge\'s states stand right under its moves, and the Lesson\'s Run list and P fit the screen in projector mode', async () => {
  const phone = { viewport: { width: 390, height: 844 }, scale: 2 };
  const { page, problems } = await openApp(env.browser, `${env.server.url}?challenge=42`, phone);
  const { controls, states } = await page.evaluate(() => ({ controls: document.getElementById('controls').getBoundingClientRect().bottom, states: document.getElementById('states').getBoundingClientRect().top }));
  assert.ok(states - controls >= 0 && states - controls < 40, `the states ${states - controls} px under the moves`);
  await page.close();
  const lesson = await openApp(env.browser, `${env.server.url}?lesson&projector`, phone);
  const fit = await lesson.page.evaluate(() => {
    const box = document.querySelector('.lesson-matrix-box');
    return { select: document.getElementById('lesson-source').getBoundingClientRect().right, panel: document.getElementById('lesson').getBoundingClientRect().right,
      matrix: box.scrollWidth <= box.clientWidth + 1, page: document.documentElement.scrollWidth };
  });
  assert.ok(fit.select <= fit.panel && fit.matrix && fit.page <= 390, JSON.stringify(fit));
  assert.deepEqual([...problems, ...lesson.problems], []);
  await lesson.page.close();
});

/** Make moves by hand, as a student who read the states would, until the
 *  round is over: a Turn while β is open, a Reverse while γ is, else a Tilt. */
async function play(page) {
  await page.evaluate(() => { const s = document.getElementById('speed'); s.value = '100'; s.dispatchEvent(new Event('input')); });
  for (let i = 0; i < 12 && !(await page.locator('#challenge-next').isEnabled()); i++) {
    const open = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#states li')].map((li) => [li.dataset.key, li.dataset.status !== 'determined'])));
    const key = open.beta_deg ? 'turn' : open.gamma_deg ? 'reverse' : 'tilt';
    const before = await page.locator('#announce').textContent();
    await page.locator(`#move-${key}`).click();
    // The contact made is filtered to its end: the status is announced anew.
    await page.waitForFunction((was) => document.querySelector('#announce').textContent !== was, before);
  }
}

test('a challenge round is scored against greedy, and the link gives the class the same round', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?challenge=42`);
  assert.equal(await page.evaluate(() => document.documentElement.dataset.screen), 'challenge');
  assert.match(await page.locator('#challenge-round').textContent(), /Challenge 42 · round 1/);
  assert.match(await page.locator('#challenge-link').inputValue(), /\?challenge=42$/);
  // No hints: the gains and the ● are hidden, the strategy's Next is not offered.
  assert.equal(await page.locator('#next').isVisible(), false);
  assert.equal(await page.locator('#move-turn .gain').isVisible(), false);
  // The combined moves greedy may make are offered too, without their gains.
  assert.ok(await page.locator('#combined').isVisible());
  const combined = await page.locator('#combined option').allTextContents();
  assert.ok(combined.includes('Turn + Reverse') && combined.every((c) => !c.includes('(')), combined.join(' | '));
  // Two students' first contacts, filtered to their end, read the same.
  const other = await openApp(env.browser, `${env.server.url}?challenge=42`);
  const afterFirst = async (p) => {
    await p.evaluate(() => { const s = document.getElementById('speed'); s.value = '100'; s.dispatchEvent(new Event('input')); });
    await p.waitForFunction(() => document.querySelector('#announce').textContent !== '');
    return p.locator('#states').textContent();
  };
  assert.equal(await afterFirst(other.page), await afterFirst(page), 'the same first contact for everyone');
  await other.page.close();
  await play(page);
  const result = await page.locator('#challenge-result').textContent();
  assert.match(result, /Round 1: you identified it in \d+ contacts; the greedy strategy needs \d+, moving .+\. (You beat it|You matched it|It needs \d+ fewer)\./);
  // Greedy's changes, named: one before each contact after the first, each of one move or more.
  const [, needs, changes] = /needs (\d+), moving (.+?)\. (You|It)/.exec(result);
  const named = changes.split(', then ');
  assert.equal(named.length, Number(needs) - 1, result);
  const move = '(Turn 180°|Reverse sliding|Tilt [+−-]?\\d+(\\.\\d+)?°)';
  for (const m of named) assert.match(m, new RegExp(`^${move}( \\+ ${move})*$`), result);
  assert.match(await page.locator('#challenge-score caption').textContent(), /Score: \d of 1 rounds matched or beaten/);
  // A round scored takes no more moves, nor an undo; the next round does.
  for (const id of ['move-turn', 'move-tilt', 'move-reverse', 'undo']) assert.equal(await page.locator(`#${id}`).isDisabled(), true, id);
  await page.locator('#challenge-next').click();
  assert.match(await page.locator('#challenge-round').textContent(), /round 2/);
  assert.equal(await page.locator('#challenge-next').isDisabled(), true);
  await page.waitForFunction(() => !document.getElementById('move-turn').disabled);
  await page.screenshot({ path: join(output, 'challenge-1280x720.png') });
  assert.deepEqual(problems, []);
  await page.close();
});

/** What the screen shows of its run: the contacts logged, the states strip. */
const runShown = (page) => page.evaluate(() => ({
  contacts: document.querySelectorAll('#log > li').length,
  states: document.getElementById('states').textContent,
}));

test('a round scored at a projector\'s short window keeps the charts\' height: the result beside the score, the task out of the way', async () => {
  const { page, problems } = await openApp(env.browser, `${env.server.url}?challenge=42&projector`, { viewport: { width: 1280, height: 590 } });
  assert.ok(await page.locator('#challenge-task').isVisible(), 'the task, before the round is over');
  await play(page);
  assert.equal(await page.locator('#challenge-task').isVisible(), false);
  const box = (sel) => page.locator(sel).boundingBox();
  const [result, score, traces, scene] = await Promise.all(['#challenge-result', '#challenge-score', '#traces', '#scene'].map(box));
  assert.ok(score.x >= result.x + result.width, `the score beside the result: ${JSON.stringify({ result, score })}`);
  // Before: the result, the score's table and the task above the charts left the traces 94 px and the scene 80 px.
  assert.ok(traces.height >= 170 && scene.height >= 160, `traces ${traces.height} px, scene ${scene.height} px tall`);
  await page.screenshot({ path: join(output, 'challenge-1280x590-projector-scored.png') });
  await page.locator('#challenge-next').click();
  assert.ok(await page.locator('#challenge-task').isVisible(), 'the task again for the next round');
  assert.deepEqual(problems, []);
  await page.close();
});

test('each screen keeps its own run: the Lesson and the Challenge lose nothing of the Lab\'s, nor the Lesson of the Challenge\'s', async () => {
  const { page, problems } = await openApp(env.browser, env.server.url);
  const idle = () => page.waitForFunction(() => !document.querySelector('#status-main').textContent.includes('filtering'), null, { timeout: 30000 });
  await page.locator('#speed').fill('100');
  // The Lab: a drawn truth, a Reverse by hand (paper sequence 1 turns first).
  await page.getByRole('button', { name: 'Randomise truth', exact: true }).click();
  await idle();
  await page.locator('#move-reverse').click();
  await contactsDone(page, 2);
  const lab = await runShown(page);
  // The Lesson tells paper sequence 1 in a copy; the Lab's run is as it was.
  await page.locator('#screen-lesson').click();
  await page.locator('#lesson-next').click();
  assert.equal(await step(page), 2);
  assert.notEqual((await runShown(page)).states, lab.states);
  await page.locator('#screen-lab').click();
  assert.deepEqual(await runShown(page), lab);
  // The Lesson of the Lab's own run, chosen after paper sequence 1 was
  // told, tells the Lab's Reverse.
  await page.locator('#screen-lesson').click();
  await page.selectOption('#lesson-source', 'run');
  assert.equal(await page.locator('[data-lesson-step="1"]').count(), 1);
  await blur(page);
  await page.keyboard.press('PageDown');
  await page.keyboard.press('PageDown');
  assert.equal(await page.locator('#lesson-live h3').textContent(), 'Before contact 2: Reverse sliding');
  // The Challenge's round, a move into it, survives a visit to the Lesson.
  await page.locator('#screen-challenge').click();
  await idle();
  await page.locator('#move-turn').click();
  await contactsDone(page, 2);
  const round = await runShown(page);
  await page.locator('#screen-lesson').click();
  await page.locator('#screen-challenge').click();
  assert.deepEqual(await runShown(page), round);
  await page.locator('#screen-lab').click();
  assert.deepEqual(await runShown(page), lab);
  assert.deepEqual(problems, []);
  await page.close();
});

test('axe-core finds no serious or critical violation on the Lesson and the Challenge at a projector window and a phone', async () => {
  for (const [width, height] of [[1280, 590], [390, 844]]) {
    for (const query of ['?lesson', '?lesson&projector', '?challenge=7', '?challenge=7&projector']) {
      const { page, problems } = await openApp(env.browser, env.server.url + query, { viewport: { width, height } });
      if (query.startsWith('?lesson')) for (let i = 0; i < 2; i++) await page.locator('#lesson-next').click();
      await page.addScriptTag({ path: join(root, 'node_modules', 'axe-core', 'axe.min.js') });
      const violations = await page.evaluate(async () =>
        (await window.axe.run(document, { resultTypes: ['violations'] })).violations
          .filter((v) => v.impact === 'serious' || v.impact === 'critical')
          .map((v) => `${v.id} (${v.impact}): ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`));
      assert.deepEqual(violations, [], `${width}×${height} ${query}`);
      if (width === 390) await page.screenshot({ path: join(output, `${query.startsWith('?lesson') ? 'lesson' : 'challenge'}-390x844${query.includes('projector') ? '-projector' : ''}.png`), fullPage: false });
      assert.deepEqual(problems, []);
      await page.close();
    }
  }
});
