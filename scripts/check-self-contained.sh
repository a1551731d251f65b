#!/usr/bin/env bash
# Fails when a file of the repository refers to the folder beside it that a user who clones only
# this repository does not have (its name is spelt with a bracket here so this file passes).
set -euo pipefail
cd "$(dirname "$0")/.."
pattern='\.\.[/]shared'
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  hits=$(git grep -nIE "$pattern" -- . || true)
else
  hits=$(grep -rnIE "$pattern" --exclude-dir=.git --exclude-dir=build --exclude-dir=node_modules --exclude-dir=dist . || true)
fi
if [[ -n "$hits" ]]; then
  echo "these lines refer to files outside the repository (copy what they need into worlds/third_party/):"
  echo "$hits"
  exit 1
fi
echo "self-contained: no reference outside the repository"
