-- fbpack database: the provenance of each result.
-- fbpack_commit is the git commit (short hash) of the binary that computed the result,
-- as `fbpack import` reads it from a results dataset or the store writes it when a job
-- finishes; 'unknown' for a build outside a git checkout, NULL for rows stored before
-- this migration (their dataset export names the commit with --commit).
-- Never edit a migration once committed: add the next one.
ALTER TABLE results ADD COLUMN fbpack_commit TEXT;
