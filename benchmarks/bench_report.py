"""What every benchmark script does with its table: print it, and write it to --out when
given (the committed results/ files)."""

import pathlib


def emit(lines: list, out: str | pathlib.Path | None) -> None:
    text = "\n".join(lines)
    print(text)
    if out:
        pathlib.Path(out).write_text(text + "\n")
