# The main job's two pipelines side by side under one jobserver (scripts/run-example.sh):
# the generated family's generative half and the bundled shapes, then the report of both.
# Variables given on the command line (FULL=1, ...) reach every sub-make.
PIPE = $(MAKE) --no-print-directory -f Makefile.pipeline

.PHONY: all family bundled
all: family bundled
	+$(PIPE) all density interpolation REPORT_ALSO=work/family

# Every map's free rotation fixed by its Willmore moment frame (docs/stages/align.md).
family:
	+$(PIPE) WORK=work/family DATASET=generated ALIGN_ROTATION=willmore \
	  generate latent-interpolation clustering

bundled:
	+$(PIPE) report-inputs density interpolation
