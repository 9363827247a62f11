// The colours of the scene and the uncertainty views. Every text colour has at least 4.5:1 contrast on white.
export const PALETTES = {
  normal: {
    ink: '#1e1e1e',
    muted: '#6b6b6b',
    blue: '#0072b2',
    vermillion: '#c15400',
    green: '#00734f',
    orange: '#e69f00',
    steel: '#8d99a6',
    body: '#4a5560',
    finger: 'rgba(90, 102, 114, 0.9)',
    peg: '#d9dde2',
  },
  // For projectors: black ink, darker and more saturated colours.
  contrast: {
    ink: '#000000',
    muted: '#3d3d3d',
    blue: '#005a8c',
    vermillion: '#a94400',
    green: '#00664a',
    orange: '#d98c00',
    steel: '#66727f',
    body: '#252d35',
    finger: 'rgba(45, 54, 63, 0.95)',
    peg: '#d4d9de',
  },
};
