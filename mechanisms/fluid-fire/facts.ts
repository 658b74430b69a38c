/** Facts the fluid-fire page reads from its built objects, under the keys its metrics read them by. */
export const FLUID_FIRE_FACTS = {
  fluidTextures: 'built.fluid.textures',
  /** Constant-bound loops in the raymarch's generated fragment WGSL, and the first one's bound. */
  raymarchLoops: 'built.fluid.raymarch-loops',
  raymarchLoopBound: 'built.fluid.raymarch-loop-bound',
  /** The grids as the velocity A and dye A textures were allocated (texels per axis). */
  physicsGrid: 'built.fluid.physics-',
  renderGrid: 'built.fluid.render-',
} as const;
