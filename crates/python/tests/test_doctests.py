"""The examples in the docstrings run."""

import doctest

import tetcloud


def test_docstring_examples():
    for obj in (tetcloud, tetcloud.delaunay):
        finder = doctest.DocTestFinder(recurse=False)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
        for test in finder.find(obj, obj.__name__, globs={}):
            runner.run(test)
        assert runner.failures == 0, obj.__name__
        assert runner.tries > 0, obj.__name__
