# Plant unit tests (label unit).
