# The main job's two pipelines side by side under one jobserver (scripts/run-example.sh):
# the generated family's generative half and the bundled shapes, then the report of both.
# The family's stacks come first, on every core: its two trainings are the longest chain.
# Variables given on the command line (FULL=1, ...) reach every sub-make.
PIPE = $(MAKE) --no-print-directory -f Makefile.pipeline
# Every map's free rotation fixed by its Willmore moment frame (docs/stages/align.md).
FAMILY = WORK=work/family DATASET=generated ALIGN_ROTATION=willmore

.PHONY: all family family-stacks bundled
all: family bundled
	+$(PIPE) all density interpolation REPORT_ALSO=work/family

family-stacks:
	+$(PIPE) $(FAMILY) work/family/stack/curvature.h5 work/family/stack/coords.h5

family: family-stacks
	+$(PIPE) $(FAMILY) generate latent-interpolation clustering

bundled: family-stacks
	+$(PIPE) report-inputs density interpolation
