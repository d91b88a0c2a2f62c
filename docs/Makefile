# The documentation site: `make -C docs html` (from the repository root), after
# `pip install -e ".[docs]"`. Warnings are errors (-W), every one is reported before the
# build fails (--keep-going), and every cross-reference must resolve (-n, nitpicky).
SPHINXBUILD ?= sphinx-build
SPHINXOPTS  ?= -W --keep-going -n
SOURCEDIR    = .
BUILDDIR     = _build

.PHONY: html clean

html:
	$(SPHINXBUILD) $(SPHINXOPTS) -b html "$(SOURCEDIR)" "$(BUILDDIR)/html"

# Removes the build and everything the build generates (API pages, rendered galleries).
clean:
	rm -rf "$(BUILDDIR)" api/modules api/generated tutorials howto
