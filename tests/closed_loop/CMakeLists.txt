# Closed-loop tests (label closed_loop).
