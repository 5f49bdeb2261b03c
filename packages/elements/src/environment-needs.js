/**
 * What the scene on screen needs of an environment file, from the `background` attribute (the
 * architecture note's policy): materials read levels ≥ 1 only (level 0 is the unfiltered, sharpest
 * level, used by the skybox); `background="skybox"` also needs the background chunk when the file
 * has one, else level 0; "blur" (the PMREM's rough lods), "color" and "none" fetch neither.
 *
 * @typedef {{ levels: (index: number, info: {size: number, roughness: number}) => boolean,
 *   background: boolean, skybox: boolean }} EnvironmentNeeds levels: which HDRE levels to fetch;
 *   background: the background chunk, or level 0 when the file has none (loadEnvironment decides,
 *   knowing the file); skybox: the mode needs a sharp background
 */

/** Modes of the `background` attribute; the first is the default. */
export const BACKGROUNDS = Object.freeze(['skybox', 'blur', 'color', 'none']);

/**
 * @param {string} background the attribute value (unknown values: the default, skybox)
 * @returns {EnvironmentNeeds}
 */
export function needsForBackground(background) {
  const skybox = !BACKGROUNDS.includes(background) || background === 'skybox';
  return Object.freeze({
    skybox,
    background: skybox,
    levels: (index) => index >= 1,
  });
}

/**
 * Whether `next` asks for something `previous` did not fetch (a switch to skybox after a load
 * made for "none" or "blur"): then the missing chunks are fetched.
 * @param {EnvironmentNeeds | null} previous @param {EnvironmentNeeds} next
 */
export function needsMore(previous, next) {
  if (!previous) return true;
  return (next.skybox && !previous.skybox) || (next.background && !previous.background);
}
