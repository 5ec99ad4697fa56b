"""The validator of the official SARIF 2.1.0 schema, which every SARIF log is held to."""

from __future__ import annotations

import json

import jsonschema

from paths import ROOT

#: The official SARIF 2.1.0 schema, shipped in the clone (its source and license: tests/data/README.md).
SCHEMA = ROOT / "tests" / "data" / "sarif-schema-2.1.0.json"
VALIDATOR = jsonschema.Draft4Validator(json.loads(SCHEMA.read_text()))
