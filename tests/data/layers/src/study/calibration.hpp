#pragma once
// Part of the planted layer violation (tests/data/layers): a study header core must not include.
