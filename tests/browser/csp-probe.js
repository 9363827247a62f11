// What the config reader once did, which a strict policy must refuse.
try {
  window.probed = typeof Function('return 1');
} catch (e) {
  window.probed = e.name;
}
