#!/usr/bin/env bash
# Run the README's commands, in order, on a fresh clone of this repository:
#   make demo, make test, then the example block of docs/offline.md as written.
# Not part of `make test` (it would run the suite twice); run it before a release:
#   bash tools/readme_fresh_clone.sh [/tmp/railload-readme]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${1:-/tmp/railload-readme}"
rm -rf "$work"
git clone -q "$repo" "$work"
cd "$work"
echo "== make demo"; make demo </dev/null
echo "== make test"; make test </dev/null
# shellcheck disable=SC1091
source .ci/env.sh
echo "== docs/offline.md examples"
python - <<'PY' > /tmp/railload-readme-examples.sh
import re, pathlib
text = pathlib.Path("docs/offline.md").read_text()
block = re.search(r"For example.*?```sh\n(.*?)```", text, flags=re.S).group(1)
print("set -euxo pipefail\n" + block)
PY
bash /tmp/railload-readme-examples.sh
echo "README commands: all passed on a fresh clone in $work"
