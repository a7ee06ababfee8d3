"""Table I's TEB+FC, Fixed+FC and PT+FC rows (and Oracle+FC with a 4th argument `oracle`)
for a barn-train run that stopped after pt (the eval stage then needed rc and pt2 too), with the
eval stage's own functions; how seed-0/eval_table1.md was made:

  .venv/bin/python partial_eval.py RUN_FOLDER RUN_FOLDER/config.toml SEED [oracle]"""
import json
import pathlib
import sys

from barn_gym.pipeline import config as cfg
from barn_gym.pipeline.stages.eval import oracle_of
from barn_gym.pipeline.table1 import combine, evaluate_row, markdown, paired_to_fixed, report_name

root, config, seed = pathlib.Path(sys.argv[1]), cfg.load(sys.argv[2]), int(sys.argv[3])
folder = root / "eval_partial"
folder.mkdir(exist_ok=True)
fixed = json.loads((root / "fixed" / "setting.json").read_text())["params"]
rows = {}
methods = (("TEB+FC", None, None), ("Fixed+FC", None, fixed), ("PT+FC", root / "pt" / "policy.msgpack", None))
for method, tuning, params in methods:
    rows[method] = evaluate_row(method, tuning, None, folder / report_name(method), config.run, config.eval, seed,
                                params=params)
if len(sys.argv) > 4 and sys.argv[4] == "oracle":
    rows["Oracle+FC"] = oracle_of(json.loads((root / "headroom" / "candidates.json").read_text()), folder, config, seed)
for method, paired in paired_to_fixed(folder, list(rows)).items():
    rows[method].update(paired)
(folder / "rows.json").write_text(json.dumps(rows, indent=2) + "\n")
table = combine([rows], config.run, config.eval, [seed])
text = markdown(table)
(folder / "table1.md").write_text(text + "\n")
print(text)
