// `mpirun -np N uvtrack campaign CAMPAIGN --out DIR` (docs/campaigns.md "Distributed campaigns"):
// the runs of one campaign shared by the N processes of an MPI job. Rank 0 owns the database and
// the summaries and simulates with its own threads too; every other rank simulates one run at a
// time, asking rank 0 for the next pending run each time it is free (a dynamic work queue).
// The result is the single-process campaign's, row for row (only wall times and the session's
// thread count differ). MPI is optional at build time (-DUVTRACK_WITH_MPI, on when found).
#pragma once

#include "campaign_command.hpp"

namespace uvtrack::cli {

/// Where an MPI launcher started this process: its rank and the job's size, read from the
/// launcher's environment (Open MPI's OMPI_COMM_WORLD_RANK/SIZE; PMI_RANK/PMI_SIZE of MPICH's
/// Hydra and Slurm's PMI2). size 0 when no launcher started it.
struct LaunchInfo {
  int rank = 0;
  int size = 0;
};
LaunchInfo MpiLaunch();

/// True when this executable was built with MPI.
bool BuiltWithMpi();

/// The campaign command as one process of an MPI job: every rank loads and plans the campaign
/// itself (the files must be the same on every host; rank 0 checks that every rank read the same
/// campaign), rank 0 executes it with the others as remote workers and writes the summaries.
/// A bad campaign is reported once (by rank 0) and every rank exits 2. Without MPI in the build:
/// throws uvtrack::Error when started with more than one process.
int RunCampaignCommandMpi(const CampaignCommand& c, bool quiet);

}  // namespace uvtrack::cli
