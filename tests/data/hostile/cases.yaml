# The hostile corpus: every file here, the command it is given to, and what the user must see.
# {file} is the file's path. Every case must end with one clean error (exit status and a
# message naming the file and the place), never a traceback, and write nothing.
# Read by tests/test_hostile.py; add a file and a line here to add a case.
- {file: scene-huge-table.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-huge-table.yaml:1:16: table.size.0: Input should be less than or equal to 2"}
- {file: scene-repeated-key.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-repeated-key.yaml:3:3: 'mass' is given twice"}
- {file: scene-not-utf8.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-not-utf8.yaml:2:15: the file is not UTF-8 text (byte 0xff)"}
- {file: scene-deep-nesting.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "exceeded maximum nesting depth"}
- {file: scene-python-tag.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-python-tag.yaml:1:9: the tag '!!python/object/apply:os.system' is not allowed"}
- {file: scene-alias-bomb.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-alias-bomb.yaml:1:4: anchors ('&a') are not allowed"}
- {file: scene-nan-mass.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-nan-mass.yaml:1:16: object.mass: Input should be a finite number"}
- {file: scene-infinite-position.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-infinite-position.yaml:1:27: object.position.1: Input should be a finite number"}
- {file: scene-misspelt-field.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-misspelt-field.yaml:2:3: unknown key 'frition'\n    hint: did you mean 'friction'?"}
- {file: scene-a-list.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-a-list.yaml:1:1: the file: Input should be a mapping"}
- {file: scene-control-character.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-control-character.yaml:1:21: not valid YAML: the control character #x0007"}
- {file: scene-off-the-table.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "the object's position or region lies outside the table top"}
- {file: scene-huge-colour.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-huge-colour.yaml:1:19: object.colour.0: Input should be less than or equal to 1"}
- {file: scene-block-scalar-key.yaml, args: [run, GRASP, --scene, "{file}"], exit: 1,
   message: "scene-block-scalar-key.yaml:2:5: unknown key 'mass\\n'\n    hint: did you mean 'mass'?"}
- {file: config-repeated-key.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-repeated-key.yaml:2:1: 'hidden' is given twice"}
- {file: config-infinite-learning-rate.yaml, args: [train, --config, "{file}", --out, "{out}"],
   exit: 1, message: "config-infinite-learning-rate.yaml:1:16: learning_rate: Input should be a finite number"}
- {file: config-nan-momentum.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-nan-momentum.yaml:1:11: momentum: Input should be a finite number"}
- {file: config-misspelt-key.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-misspelt-key.yaml:1:1: unknown key 'momentun'\n    hint: did you mean 'momentum'?"}
- {file: config-not-utf8.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-not-utf8.yaml:1:13: the file is not UTF-8 text (byte 0xc3)"}
- {file: config-deep-nesting.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-deep-nesting.yaml:1:261: nesting deeper than 64 levels"}
- {file: config-str-tag.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-str-tag.yaml:1:9: the tag '!!str' is not allowed here"}
- {file: config-huge-hidden.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-huge-hidden.yaml:1:9: hidden: Input should be less than or equal to 10000"}
- {file: config-alias.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-alias.yaml:2:15: aliases ('*h') are not allowed"}
- {file: config-a-scalar.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-a-scalar.yaml:1:1: a config is a mapping of keys to values, not the text"}
- {file: config-two-documents.yaml, args: [train, --config, "{file}", --out, "{out}"], exit: 1,
   message: "config-two-documents.yaml:2:1: not valid YAML: expected a single document"}
- {file: lexicon-dot-dot-name.yaml, args: [train, "{file}", --learning-rate, inf], exit: 2,
   message: "'--learning-rate': inf is not in the range 0<x<=100."}
