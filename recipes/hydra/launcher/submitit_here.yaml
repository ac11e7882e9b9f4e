# submitit's local executor (`submitit_local` of hydra-submitit-launcher) with every job's files
# in one folder that exists before any job starts. With submitit_local's `.submitit/%j` a job's
# controller process can open its log before the launcher has made that job's folder, and the
# job then fails with "has not produced any output" (seen in a full test-suite run).
defaults:
  - submitit_local

submitit_folder: ${hydra.sweep.dir}/.submitit
