# Planner Arena calls dbPool(RSQLite::SQLite(), dbname = ...) and then uses the
# result with DBI::dbListTables() and dplyr::tbl(); a single DBI connection
# serves both.
dbPool <- function(drv, ...) DBI::dbConnect(drv, ...)
poolClose <- function(pool) DBI::dbDisconnect(pool)
