// Fixture of tests/ci/check_requirements.py. Verifies: GOOD-1, NOPE-7
