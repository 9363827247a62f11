// What every panel uses to reach and make the page's elements, to save
// files and to keep a choice across visits.

/** The element with this id. */
export const $ = (id) => document.getElementById(id);

/** An element with attributes and children (strings become text nodes). */
export function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (v === false || v === null || v === undefined) continue;
    if (k === 'dataset') Object.assign(node.dataset, v);
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  node.append(...children.filter((c) => c !== null && c !== undefined));
  return node;
}

/** Save `text` (a string or a Blob) as the file `name`. */
export function download(name, text, type) {
  const url = URL.createObjectURL(text instanceof Blob ? text : new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A choice kept from an earlier visit, or null. */
export const stored = (key) => { try { return localStorage.getItem(`contact-ekf-${key}`); } catch { return null; } };
/** Keep a choice for the next visit. */
export const store = (key, value) => { try { localStorage.setItem(`contact-ekf-${key}`, value); } catch { /* private mode: not kept */ } };
