# yaml-language-server: $schema=../../schemas/lexicon.schema.json
# A deeper lexicon for the recurrent network: five levels (BG to HG4) over the paper's eight
# primitives, where each level's words chain the level below, so expansions grow to 7-9 (HG3)
# and 11-12 (HG4) primitives and repeat them (BARTER has GRASP four times). It shows how errors of
# grounding transfer compound with level and length (docs/network.md, "The recurrent model").
name: deep-sequences
description: Action words in five levels, with expansions up to twelve primitives long.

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
  # HG1: primitives only (2-3 long).
  GIVE:    {is: GRASP and PUSH and RELEASE, gloss: take the object and hand it away}
  RECEIVE: {is: PULL and GRASP, gloss: draw the object in and take hold of it}
  KEEP:    {is: GRASP and STOP, gloss: hold on to the object}
  # HG2: an HG1 word and primitives (3-5 long).
  ACCEPT:  {is: KEEP and SMILE and STOP, gloss: take the object gladly}
  REJECT:  {is: FROWN and GIVE and NEUTRAL, gloss: "hand the object back, frowning"}
  FETCH:   {is: RECEIVE and STOP, gloss: bring the object in and hold it}
  # HG3: HG2 words chained (7-9 long).
  TRADE:   {is: ACCEPT and REJECT, gloss: "take one object gladly, hand another back"}
  SERVE:   {is: FETCH and GIVE and SMILE, gloss: "bring the object in, hand it on, smiling"}
  # HG4: an HG3 word and more (11-12 long).
  BARTER:  {is: TRADE and FETCH, gloss: "trade, then bring the object in"}
  HOST:    {is: SERVE and ACCEPT, gloss: "serve, then take an object gladly"}
