"""The controller as a real-time component (issue 29): the crane's message set over LCM
(``messages``), the controller and its simulated crane as two diagrams, and the two run
together in real time (``crane_loop``)."""
