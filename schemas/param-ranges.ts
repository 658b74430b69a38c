import { z } from 'zod';

/** Bounded numbers, the building blocks of every graph's parameter schema. */
export const int = (min: number, max: number) => z.number().int().min(min).max(max);
export const real = (min: number, max: number) => z.number().min(min).max(max);
export const vec3Of = (min: number, max: number) => z.tuple([real(min, max), real(min, max), real(min, max)]);
