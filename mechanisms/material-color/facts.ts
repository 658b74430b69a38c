/** Facts the material-color page reads from its built objects, under the keys its metrics read them by. */
export const MATERIAL_COLOR_FACTS = {
  colorTextureByte: 'built.color-texture-byte',
  dataTextureByte: 'built.data-texture-byte',
} as const;
