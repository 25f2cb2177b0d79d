from pathlib import Path

import pytest

LICENSE = "  1 This software and database is being provided to you, the LICENSEE, by\n"


POS_CODE = {"noun": "n", "verb": "v", "adj": "a", "adv": "r"}

# A tiny WordNet: synsets as (part of speech, lemmas, gloss with its quoted examples).
SYNSETS = [
    ("noun", ["dog", "domestic_dog"], 'a domesticated canine animal; "the dog barked all night"'),
    ("noun", ["canine"], "a carnivorous animal with teeth for tearing meat; includes dogs"),
    ("noun", ["animal"], "a living organism that feeds and moves"),
    ("noun", ["organism"], "a living animal or plant"),
    ("noun", ["hot_dog"], "a hot sausage served in a bun"),
    ("noun", ["sausage"], "minced meat in a casing; often eaten as a hot dog"),
    ("noun", ["meat"], "the flesh of an animal eaten as food"),
    ("noun", ["add-on"], "a thing added to another thing"),
    ("noun", ["add_on"], "an extra part added"),
    ("noun", ["thing", "part"], "an entity"),
    ("noun", ["entity"], "a thing"),
    ("noun", [".22"], "a small caliber rifle"),
    ("noun", ["tooth"], "a hard bony structure in the mouth"),
    ("noun", ["mouth"], "the opening through which food enters; has teeth"),
    ("noun", ["food", "bun", "casing", "plant", "rifle", "night"], "food"),
    ("verb", ["bark"], "make the sound of a dog"),
    ("verb", ["feed", "eat"], "take in food"),
    ("verb", ["move", "serve", "tear", "enter", "add", "include", "mince"], "move"),
    ("adj", ["living", "carnivorous", "domesticated", "hot", "small", "hard", "bony"], "living"),
    ("adj", ["extra"], "more than is needed"),
    ("adv", ["often"], "many times"),
    ("noun", ["sound", "structure", "opening", "flesh", "caliber", "times"], "a sound"),
    ("adj", ["many"], "a great number of"),
    ("noun", ["number"], "a number"),
    ("adj", ["great"], "great"),
    ("verb", ["make"], "make"),
    ("noun", ["make"], "a brand of thing"),
    ("noun", ["brand"], "a make of thing"),
]
EXCEPTIONS = {"noun": {"teeth": "tooth"}, "verb": {"eaten": "eat", "made": "make"}}


def write_wordnet(directory: Path, synsets=SYNSETS, exceptions=EXCEPTIONS) -> Path:
    """The database files of a tiny WordNet in WordNet 3.0's own format, byte offsets and all."""
    directory.mkdir(parents=True, exist_ok=True)
    index: dict[str, dict[str, list[str]]] = {pos: {} for pos in POS_CODE}
    for pos, code in POS_CODE.items():
        lines = [LICENSE]
        offset = len(LICENSE)
        for number, (synset_pos, lemmas, gloss) in enumerate(synsets):
            if synset_pos != pos:
                continue
            words = " ".join(f"{lemma} 0" for lemma in lemmas)
            line = f"{offset:08d} {number:02d} {code} {len(lemmas):02x} {words} 000 | {gloss}  \n"
            for lemma in lemmas:
                index[pos].setdefault(lemma, []).append(f"{offset:08d}")
            lines.append(line)
            offset += len(line.encode())
        (directory / f"data.{pos}").write_text("".join(lines), encoding="utf-8")
        entries = [LICENSE]
        for lemma in sorted(index[pos]):
            offsets = index[pos][lemma]
            count = len(offsets)
            entries.append(f"{lemma} {code} {count} 1 @ {count} 0 {' '.join(offsets)}  \n")
        (directory / f"index.{pos}").write_text("".join(entries), encoding="utf-8")
    for pos, table in exceptions.items():
        text = "".join(f"{form} {base}\n" for form, base in sorted(table.items()))
        (directory / f"{pos}.exc").write_text(text, encoding="utf-8")
    return directory


@pytest.fixture
def wordnet_dir(tmp_path: Path) -> Path:
    return write_wordnet(tmp_path / "wordnet")
