"""Pickling of python-control state-space models, for process pools and dask workers.

python-control's :class:`control.StateSpace` holds a lambda and does not pickle
(version 0.10.2), so neither a plant nor a :class:`~ctrlfric.DesignResult`
(which keeps its plant) could travel to or from a worker process.  Importing
ctrlfric registers a reducer with :mod:`copyreg` that pickles a
``StateSpace`` as its matrices, sampling time, labels and name, and builds it
again with :func:`control.ss` on the other side.  Nothing changes for
objects that pickle already.

Examples
--------
>>> import pickle
>>> import ctrlfric as cf
>>> sys = cf.mass_spring_chain([1.0, 2.0], 3.0)
>>> back = pickle.loads(pickle.dumps(sys))
>>> bool((back.A == sys.A).all()), back.state_labels == sys.state_labels
(True, True)
"""

import copyreg

import control as ct
import numpy as np

__all__ = ["register"]


def _rebuild(A, B, C, D, dt, states, inputs, outputs, name):
    return ct.ss(A, B, C, D, dt, states=states, inputs=inputs, outputs=outputs, name=name)


def _reduce(sys):
    return _rebuild, (np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C),
                      np.asarray(sys.D), sys.dt, list(sys.state_labels),
                      list(sys.input_labels), list(sys.output_labels), sys.name)


def register():
    """Register the reducer (done once when ctrlfric is imported)."""
    copyreg.pickle(ct.StateSpace, _reduce)


register()
