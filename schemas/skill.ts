import { z } from 'zod';

/** The skills a workload's claims belong to; each graph kind belongs to one (mechanisms/registry.ts). */
export const Skill = z.enum(['threejs-procedural-materials', 'threejs-ambient-contact-shading', 'threejs-procedural-vfx']);
export type Skill = z.infer<typeof Skill>;
