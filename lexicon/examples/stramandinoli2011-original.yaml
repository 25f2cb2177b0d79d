# yaml-language-server: $schema=../../schemas/lexicon.schema.json
# The first version of this project's reading of the paper's lexicon, kept so that the figures
# measured on it (docs/network.md: stuck seeds at HG2) can be reproduced:
#   kb replicate lexicon/examples/stramandinoli2011-original.yaml
# Its invented REJECT (FROWN and GIVE and NEUTRAL) asks for two facial expressions at once;
# lexicon/stramandinoli2011.yaml revises it.
#
# The lexicon of Stramandinoli, Cangelosi & Marocco (2011), "Towards the Grounding of Abstract
# Words: A Neural Network Model for Cognitive Robots", IJCNN 2011.
#
# The paper names all 14 words and their stages (BG, HG1, HG2), but publishes only two
# descriptions: KEEP is GRASP and STOP, and ACCEPT is KEEP and SMILE and STOP. The other four
# (GIVE, RECEIVE, REJECT, PICK) are this project's choices, marked below. They keep the
# paper's stages (HG1 words use only primitives, HG2 words use at least one HG1 word), give
# every word a different set of primitives (the network could not tell two equal sets apart),
# use every primitive at least once, and run as physically sensible sequences on the robot.
name: stramandinoli2011-original
description: The paper's 14 action words, in three stages of grounding (first version).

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
  RECEIVE: {is: PULL and GRASP, gloss: draw the object in and take hold of it}           # this project's
  KEEP:    {is: GRASP and STOP, gloss: hold on to the object}                            # the paper's
  # HG2: at least one HG1 word in the description.
  ACCEPT:  {is: KEEP and SMILE and STOP, gloss: take the object gladly}                  # the paper's
  REJECT:  {is: FROWN and GIVE and NEUTRAL, gloss: "hand the object back, frowning"}       # this project's
  PICK:    {is: KEEP and PULL, gloss: choose the object and bring it in}                 # this project's
