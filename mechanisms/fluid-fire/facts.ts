/** Facts the fluid-fire page reads from its built objects, under the keys its metrics read them by. */
export const FLUID_FIRE_FACTS = {
  fluidTextures: 'built.fluid.textures',
} as const;
