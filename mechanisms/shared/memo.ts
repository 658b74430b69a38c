/**
 * `make` computed once per key object: later calls with the same object return its first result.
 * Keys are held weakly, so a readback, a decoded target or a draw is forgotten with its owner.
 */
export function memoized<K extends object, V>(make: (key: K) => V): (key: K) => V {
  const known = new WeakMap<K, V>();
  return (key) => {
    if (known.has(key)) return known.get(key) as V;
    const made = make(key);
    known.set(key, made);
    return made;
  };
}
