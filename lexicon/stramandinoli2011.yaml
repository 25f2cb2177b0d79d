# yaml-language-server: $schema=../schemas/lexicon.schema.json
# The lexicon of Stramandinoli, Cangelosi & Marocco (2011), "Towards the Grounding of Abstract
# Words: A Neural Network Model for Cognitive Robots", IJCNN 2011.
#
# The paper names all 14 words and their stages (BG, HG1, HG2), but publishes only two
# descriptions: KEEP is GRASP and STOP, and ACCEPT is KEEP and SMILE and STOP. The other four
# (GIVE, RECEIVE, REJECT, PICK) are this project's choices, marked below. They keep the
# paper's stages (HG1 words use only primitives, HG2 words use at least one HG1 word), give
# every word a different set of primitives (the network could not tell two equal sets apart),
# use every primitive at least once, ask for at most one facial expression per word, and run
# as physically sensible sequences on the robot.
#
# Revised: REJECT was FROWN and GIVE and NEUTRAL, two expressions at once (a frown and a
# neutral face); it stuck the network at HG2 in 9.1 % of seeds [7.5-11.0] (1,000 seeds,
# default reading), 88 % of them on FROWN or NEUTRAL. REJECT is now FROWN and GIVE, and
# NEUTRAL, which only REJECT used, ends RECEIVE: HG2 sticks in 2.3 % [1.5-3.4], HG1 in 4.0 %
# [3.0-5.4] (was 3.5 %). The first version is lexicon/examples/stramandinoli2011-original.yaml.
name: stramandinoli2011
description: The paper's 14 action words, in three stages of grounding.

primitives:
  PUSH:    {motor: push,    gloss: move the object away from the body}
  PULL:    {motor: pull,    gloss: bring the object toward the body}
  GRASP:   {motor: grasp,   gloss: close the hand around the object}
  RELEASE: {motor: release, gloss: open the hand and let the object go}
  STOP:    {motor: stop,    gloss: hold still}
  SMILE:   {motor: smile,   gloss: show a happy face}
  FROWN:   {motor: frown,   gloss: show an unhappy face}
  NEUTRAL: {motor: neutral, gloss: show a neutral face}

words:
  # HG1: only primitives in the description.
  GIVE:    {is: GRASP and PUSH and RELEASE, gloss: take the object and hand it away}   # this project's
  RECEIVE: {is: PULL and GRASP and NEUTRAL, gloss: "draw the object in, take hold of it, calmly"}  # this project's
  KEEP:    {is: GRASP and STOP, gloss: hold on to the object}                            # the paper's
  # HG2: at least one HG1 word in the description.
  ACCEPT:  {is: KEEP and SMILE and STOP, gloss: take the object gladly}                  # the paper's
  REJECT:  {is: FROWN and GIVE, gloss: "hand the object back, frowning"}                 # this project's (revised)
  PICK:    {is: KEEP and PULL, gloss: choose the object and bring it in}                 # this project's
