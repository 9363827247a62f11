// The teacher notes are written once, in docs/teacher-notes.md; the app's
// Teacher notes dialog holds the same text, made by scripts/teacher-notes.mjs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { BEGIN, END, expected, render, withNotes } from '../../scripts/teacher-notes.mjs';

test('index.html holds the teacher notes of docs/teacher-notes.md', async () => {
  const [now, want] = await expected();
  assert.ok(now === want, 'index.html is stale: run node scripts/teacher-notes.mjs');
});

test('the notes cover what a lesson needs', async () => {
  const [, html] = await expected();
  const notes = html.slice(html.indexOf(BEGIN), html.indexOf(END));
  for (const heading of ['Learning goals', 'A 50-minute lesson', 'Discussion questions, with answers', 'Known traps', 'Running the app without a network']) {
    assert.ok(notes.includes(`>${heading}</h3>`), `no section "${heading}"`);
  }
  assert.ok(notes.includes('dist/contact-ekf.html'), 'the offline file is not named');
});

test('the markdown becomes the HTML a dialog shows', () => {
  const md = '# Title\n<!-- for editors -->\n\nA *b* **c** `d<e>` [f](#glossary-nees)\ngoes on.\n\n## Goals\n\n- one\n  more\n- two\n\n1. first\n   - inner\n2. second\n\n### Why?\n\nBecause.\n';
  assert.equal(render(md), [
    '<p>A <em>b</em> <strong>c</strong> <code>d&lt;e&gt;</code> <a href="#glossary-nees">f</a> goes on.</p>',
    '<h3 id="teacher-goals">Goals</h3>',
    '<ul><li>one more</li><li>two</li></ul>',
    '<ol><li>first<ul><li>inner</li></ul></li><li>second</li></ol>',
    '<h4 id="teacher-why">Why?</h4>',
    '<p>Because.</p>',
    '',
  ].join('\n'));
});

test('a stale copy is replaced between the markers, and nothing else', () => {
  const page = `<p>before</p>\n${BEGIN}<p>old</p>\n${END}\n<p>after</p>`;
  assert.equal(withNotes(page, '<p>new</p>\n'), `<p>before</p>\n${BEGIN}<p>new</p>\n${END}\n<p>after</p>`);
  assert.throws(() => withNotes('<p>no markers</p>', ''), /no teacher-notes markers/);
});
