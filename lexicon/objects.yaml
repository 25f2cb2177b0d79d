# yaml-language-server: $schema=../schemas/objects.schema.json
# The objects the robot is shown (the paper's Section III.A), with how much it likes each.
# Validate: kb validate --objects lexicon/objects.yaml
name: objects
description: >
  Light, red-ish, easy to hold objects are liked. Each label is
  likeness = 0.55 light + 0.30 red + 0.15 hold, plus a little noise, where
  light = 1 at 0.10 kg or less, falling linearly to 0 at 0.40 kg or more;
  red = (R - max(G, B)) / 0.6, clipped to [0, 1];
  hold = 1 - |size - 0.05 m| / 0.03 m, clipped to [0, 1], halved for a sphere (it rolls).
  The noise is normal with standard deviation 0.03 (numpy default_rng(17)); the result
  is clipped to [0, 1] and rounded to two decimals. Liked (ACCEPT) means likeness >= 0.5.
  The held-out split is every third object in file order (the 3rd, 6th, 9th, ...):
  never trained on, judged after training.
decisions: {accept: ACCEPT, reject: REJECT}
held_out: [LIGHT_WHITE_BALL, ORANGE_BALL, SMALL_BROWN_BALL, LIGHT_PINK_BALL, TEAL_BALL, BIG_WHITE_BALL, TEAL_BALL_2, WHITE_BALL_2, HEAVY_CRIMSON_BALL, HEAVY_BROWN_CAN, SMALL_CRIMSON_BALL, HEAVY_BLUE_BLOCK]
objects:
  RED_BALL: {shape: sphere, size: 0.043, mass: 0.2, colour: [0.86, 0.08, 0.05], likeness: 0.71}
  LIGHT_PURPLE_CAN: {shape: cylinder, size: 0.056, mass: 0.08, colour: [0.47, 0.14, 0.65], likeness: 0.61}
  LIGHT_WHITE_BALL: {shape: sphere, size: 0.035, mass: 0.12, colour: [0.94, 0.9, 0.95], likeness: 0.55}
  BIG_YELLOW_CAN: {shape: cylinder, size: 0.064, mass: 0.21, colour: [0.94, 0.81, 0.13], likeness: 0.42}
  LIGHT_ORANGE_BALL: {shape: sphere, size: 0.055, mass: 0.14, colour: [0.86, 0.42, 0.05], likeness: 0.75}
  ORANGE_BALL: {shape: sphere, size: 0.052, mass: 0.31, colour: [0.96, 0.49, 0.1], likeness: 0.48}
  SMALL_SCARLET_BALL: {shape: sphere, size: 0.041, mass: 0.19, colour: [0.95, 0.21, 0.07], likeness: 0.71}
  RED_BLOCK: {shape: cube, size: 0.047, mass: 0.27, colour: [0.82, 0.07, 0.15], likeness: 0.67}
  SMALL_BROWN_BALL: {shape: sphere, size: 0.035, mass: 0.17, colour: [0.54, 0.26, 0.09], likeness: 0.55}
  LIGHT_RED_BLOCK: {shape: cube, size: 0.053, mass: 0.14, colour: [0.86, 0.11, 0.1], likeness: 0.88}
  BIG_BROWN_BALL: {shape: sphere, size: 0.061, mass: 0.3, colour: [0.46, 0.35, 0.1], likeness: 0.33}
  LIGHT_PINK_BALL: {shape: sphere, size: 0.048, mass: 0.05, colour: [0.95, 0.45, 0.57], likeness: 0.77}
  HEAVY_PURPLE_BALL: {shape: sphere, size: 0.044, mass: 0.4, colour: [0.53, 0.1, 0.67], likeness: 0.08}
  HEAVY_RED_BALL: {shape: sphere, size: 0.06, mass: 0.42, colour: [0.83, 0.14, 0.11], likeness: 0.34}
  TEAL_BALL: {shape: sphere, size: 0.052, mass: 0.27, colour: [0.19, 0.58, 0.62], likeness: 0.32}
  PINK_BALL_2: {shape: sphere, size: 0.063, mass: 0.11, colour: [0.96, 0.46, 0.63], likeness: 0.7}
  BROWN_CAN: {shape: cylinder, size: 0.051, mass: 0.16, colour: [0.56, 0.29, 0.2], likeness: 0.64}
  BIG_WHITE_BALL: {shape: sphere, size: 0.061, mass: 0.21, colour: [0.91, 0.86, 0.92], likeness: 0.38}
  LIGHT_WHITE_CAN: {shape: cylinder, size: 0.039, mass: 0.07, colour: [0.9, 0.96, 0.9], likeness: 0.65}
  HEAVY_RED_BLOCK: {shape: cube, size: 0.065, mass: 0.43, colour: [0.8, 0.14, 0.07], likeness: 0.38}
  TEAL_BALL_2: {shape: sphere, size: 0.048, mass: 0.28, colour: [0.11, 0.71, 0.58], likeness: 0.27}
  SMALL_GREEN_BLOCK: {shape: cube, size: 0.041, mass: 0.27, colour: [0.18, 0.74, 0.15], likeness: 0.34}
  LIGHT_PURPLE_BLOCK: {shape: cube, size: 0.055, mass: 0.09, colour: [0.5, 0.21, 0.67], likeness: 0.68}
  WHITE_BALL_2: {shape: sphere, size: 0.068, mass: 0.32, colour: [0.85, 0.94, 0.88], likeness: 0.2}
  LIGHT_GREEN_CAN: {shape: cylinder, size: 0.049, mass: 0.07, colour: [0.08, 0.74, 0.22], likeness: 0.67}
  RED_BLOCK_2: {shape: cube, size: 0.066, mass: 0.45, colour: [0.8, 0.1, 0.16], likeness: 0.34}
  HEAVY_CRIMSON_BALL: {shape: sphere, size: 0.048, mass: 0.4, colour: [0.63, 0.11, 0.2], likeness: 0.26}
  SMALL_PINK_BALL: {shape: sphere, size: 0.037, mass: 0.29, colour: [1, 0.42, 0.51], likeness: 0.43}
  BIG_TEAL_BLOCK: {shape: cube, size: 0.068, mass: 0.27, colour: [0.05, 0.59, 0.56], likeness: 0.29}
  HEAVY_BROWN_CAN: {shape: cylinder, size: 0.057, mass: 0.39, colour: [0.53, 0.28, 0.13], likeness: 0.26}
  GREEN_CAN: {shape: cylinder, size: 0.049, mass: 0.28, colour: [0.14, 0.69, 0.18], likeness: 0.38}
  LIGHT_PURPLE_BALL: {shape: sphere, size: 0.049, mass: 0.07, colour: [0.48, 0.14, 0.62], likeness: 0.57}
  SMALL_CRIMSON_BALL: {shape: sphere, size: 0.039, mass: 0.26, colour: [0.63, 0.02, 0.16], likeness: 0.55}
  PURPLE_BLOCK_2: {shape: cube, size: 0.04, mass: 0.11, colour: [0.5, 0.13, 0.64], likeness: 0.6}
  TEAL_BALL_3: {shape: sphere, size: 0.049, mass: 0.28, colour: [0.11, 0.58, 0.58], likeness: 0.33}
  HEAVY_BLUE_BLOCK: {shape: cube, size: 0.049, mass: 0.43, colour: [0.13, 0.23, 0.87], likeness: 0.18}
