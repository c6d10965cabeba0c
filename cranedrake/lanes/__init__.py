"""The compiled batch engine: many runs at once on the diagrams' own physics functions,
compiled by numba over lanes (``planar``, ``crane3d``, ``experiment``: one module per lane
kind, each stepping through the shared ``stepping`` module), the plain-loop reference
(``reference_loop``) and studies in resumable chunks, in process or on Dask (``study``)."""
