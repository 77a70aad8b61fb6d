"""Set-up of every test process."""

import signal

# Started in the background by a shell without job control, pytest and its workers inherit
# SIGINT ignored, and a run keeps an ignored SIGINT ignored (as nohup asks): the signal tests
# could then not interrupt their runs. The default handler, as an interactive start gives it.
signal.signal(signal.SIGINT, signal.default_int_handler)
