"""Command-line helpers shared by the benchmark scripts of bench/."""


def split_extra_args(argv):
    """(own arguments, extra polycut arguments) of `argv`: the extra ones follow a `--`

    >>> split_extra_args(["a", "b", "--", "-q", "--stage", "label"])
    (['a', 'b'], ['-q', '--stage', 'label'])
    >>> split_extra_args(["a"])
    (['a'], [])
    """
    if "--" in argv:
        i = argv.index("--")
        return argv[:i], argv[i + 1:]
    return list(argv), []
