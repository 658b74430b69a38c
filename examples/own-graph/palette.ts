/** The two stripe colours, linear RGB. */
export const stripeColours = {
  a: [0.8, 0.3, 0.1] as const,
  b: [0.1, 0.2, 0.6] as const,
};
